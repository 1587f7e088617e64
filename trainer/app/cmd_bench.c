/* cmd_bench.c - `rlarm bench`: throughput of the whole Case 2 training loop, and
 * the exact share of its simulation. Medians over repetitions (shared machines are
 * noisy); nothing here is a test.
 *
 * The split: after a warm-up of training, the same cycles are run twice from the
 * same saved state, once plain (timed) and once recording every arm_step call
 * (state in, torques); the recorded calls are then replayed alone (timed). The
 * replay is the simulation of exactly those cycles; the rest is learning and
 * bookkeeping. Times are the process's CPU time, so that other processes on a
 * shared machine slow the figures less (they still share caches and cores). */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "app/progress.h"
#include "learn/train.h"
#include <time.h>

#define CMD "bench"
#define REPS 5
/* the build's arm: case2 for two joints, the three-link preset for build/rlarm3 */
#define BENCH_PRESET (RLARM_JOINTS == 2 ? "case2" : PRESET_3LINK)
#define MAX_REC (1u << 22)

typedef struct {
    arm_state_t st; /* state before the step */
    double tau[RLARM_JOINTS]; /* torques asked for */
} rec_t;

static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static float saved[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static rec_t *rec;
static size_t n_rec;

static void recording_step(const scenario_t *s, arm_state_t *st,
                           const double tau[RLARM_JOINTS], int free_arm, rl_event_t *ev)
{
    if (n_rec < MAX_REC) {
        rec[n_rec].st = *st;
        for (int j = 0; j < RLARM_JOINTS; j++)
            rec[n_rec].tau[j] = tau[j];
        n_rec++;
    }
    arm_step(s, st, tau, free_arm, ev);
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Seconds to run `cycles` cycles; adds the steps taken to *steps. */
static double timed_cycles(trainer_t *t, long cycles, uint64_t *steps)
{
    train_stats_t st;
    memset(&st, 0, sizeof st);
    const double t0 = cpu_now();
    for (long c = 0; c < cycles; c++)
        trainer_cycle(t, TRAIN_CYCLE_TRIALS, &st);
    *steps += st.steps;
    return cpu_now() - t0;
}

static double replay(const scenario_t *s)
{
    volatile double sink = 0.0; /* keeps the replay from being optimized away */
    const double t0 = cpu_now();
    for (size_t i = 0; i < n_rec; i++) {
        arm_state_t st = rec[i].st;
        rl_event_t ev;
        arm_step(s, &st, rec[i].tau, 0, &ev);
        sink += st.th[0];
    }
    (void)sink;
    return cpu_now() - t0;
}

/* Options as parsed. */
typedef struct {
    long warm, cycles; /* --warmup, --cycles */
} bench_opts_t;

static const cli_opt_t bench_opts[] = {
    {"--warmup", CLI_INT, "N", offsetof(bench_opts_t, warm), 0, 1000, 0, NULL, NULL, 0,
     "warm-up cycles from scratch (default 30, the plateau)"},
    {"--cycles", CLI_INT, "N", offsetof(bench_opts_t, cycles), 1, 100, 0, NULL, NULL, 0,
     "cycles per repetition (default 10)"},
};

const cli_cmd_t cli_bench = {
    CMD, "measure training throughput",
    "Case 2 training: the warm-up cycles, then 5 repetitions of N cycles from the same\n"
    "state: training throughput, and the simulation's share from an exact replay.",
    bench_opts, sizeof bench_opts / sizeof bench_opts[0], cmd_bench};

int cmd_bench(int argc, char **argv)
{
    bench_opts_t o = {30, 10};
    const int prc = cli_parse(&cli_bench, argc, argv, &o, NULL);
    if (prc != 0)
        return cli_exit(prc);
    const long warm = o.warm, cycles = o.cycles;
    static scenario_t s;
    static preset_t p;
    static trainer_t t, t_saved;
    scn_default(&s);
    preset_get(BENCH_PRESET, &s, 0, &p);
    rec = malloc(sizeof *rec * MAX_REC);
    if (!rec)
        return cli_fail(CMD, 1, "out of memory");
    trainer_init(&t, &s, &p, weights, 1, 1);
    uint64_t warm_steps = 0, steps = 0;
    const double warm_s = timed_cycles(&t, warm, &warm_steps);
    t_saved = t;
    memcpy(saved, weights, sizeof(float) * cmac_weights(&p.layout));
    double train_rate[REPS], sim_rate[REPS], sim_share[REPS];
    for (int r = 0; r < REPS; r++) {
        progress_show("bench: repetition %d/%d", r + 1, REPS);
        steps = 0;
        t = t_saved;
        memcpy(weights, saved, sizeof(float) * cmac_weights(&p.layout));
        const double plain = timed_cycles(&t, cycles, &steps);
        t = t_saved;
        memcpy(weights, saved, sizeof(float) * cmac_weights(&p.layout));
        t.step = recording_step;
        n_rec = 0;
        uint64_t ignored = 0;
        (void)timed_cycles(&t, cycles, &ignored);
        const double sim = replay(&s);
        train_rate[r] = (double)steps / plain;
        sim_rate[r] = (double)n_rec / sim;
        sim_share[r] = sim / plain;
    }
    progress_done();
    free(rec);
    const double mt = median(train_rate, REPS), ms = median(sim_rate, REPS),
                 share = median(sim_share, REPS);
    printf("%s training loop, %ld cycles after %ld warm-up cycles (%.1f steps/trial),\n"
           "median of %d repetitions:\n", BENCH_PRESET, cycles, warm,
           (double)steps / (double)(cycles * TRAIN_CYCLE_TRIALS), REPS);
    printf("  whole loop (simulation, checks, CMAC, learning): %.2f M steps/s  %.0f ns/step"
           "  (target >= 2.0, aim 3.5)\n", mt * 1e-6, 1e9 / mt);
    printf("  simulation alone (arm_step replayed):            %.2f M steps/s  %.0f ns/step\n",
           ms * 1e-6, 1e9 / ms);
    printf("  split: simulation %.0f%%, learning and the rest %.0f%%\n", 100.0 * share,
           100.0 * (1.0 - share));
    printf("  warm-up from scratch: %ld cycles, %.2f M steps/s\n", warm,
           warm_s > 0 ? (double)warm_steps / warm_s * 1e-6 : 0.0);
    return 0;
}
