/* cmd_bench.c - `rlarm bench`: throughput of the whole training loop, and of its
 * simulation and learning parts alone. Medians over repetitions (shared machines
 * are noisy); nothing here is a test. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "progress.h"
#include "train.h"

#define CMD "bench"
#define REPS 5
#define LEARN_STATES 65536

static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];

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

/* Training from scratch: `cycles` cycles of `trials`, steps per second. */
static double bench_train(const scenario_t *s, const preset_t *p, long cycles, long trials)
{
    static trainer_t t;
    train_stats_t st;
    memset(&st, 0, sizeof st);
    trainer_init(&t, s, p, weights, 1, 1);
    const double t0 = progress_now();
    for (long c = 0; c < cycles; c++)
        trainer_cycle(&t, (uint32_t)trials, &st);
    return (double)st.steps / (progress_now() - t0);
}

/* The simulation alone, on trials like training's: random starts, Gaussian torques
 * of sigma 10 Nm, up to max_steps; also records states for bench_learn. */
static double bench_sim(const scenario_t *s, long steps, float (*x)[RLARM_INPUTS])
{
    prng_t g;
    prng_seed(&g, 2, 54);
    long n = 0;
    const double t0 = progress_now();
    while (n < steps) {
        arm_state_t a;
        trainer_random_start(s, &g, &a);
        for (int k = 0; k < s->max_steps && n < steps; k++, n++) {
            const double tau[2] = {10.0 * (double)prng_gauss(&g), 10.0 * (double)prng_gauss(&g)};
            rl_event_t ev;
            arm_step(s, &a, tau, 0, &ev);
            if (x)
                trainer_input(&a, x[n % LEARN_STATES]);
            if (reward_terminal(ev.kind))
                break;
        }
    }
    return (double)n / (progress_now() - t0);
}

/* The learner alone: tiles, read, act, TD error and update over recorded states. */
static double bench_learn(const preset_t *p, long steps, float (*x)[RLARM_INPUTS])
{
    static learner_t l;
    prng_t g;
    prng_seed(&g, 3, 54);
    learner_init(&l, &p->params, weights, p->layout.size, 1);
    uint32_t tiles[RLARM_CMAC_K], next[RLARM_CMAC_K];
    float out[RLARM_FUNCS], nout[RLARM_FUNCS];
    cmac_tiles(&p->layout, x[0], tiles);
    cmac_read(weights, tiles, out);
    const double t0 = progress_now();
    for (long n = 1; n <= steps; n++) {
        float tau[RLARM_JOINTS], e[2 * RLARM_JOINTS];
        learner_act(out, &g, tau, e);
        cmac_tiles(&p->layout, x[n % LEARN_STATES], next);
        cmac_read(weights, next, nout);
        learner_update(&l, tiles, e, learner_td_error(&l, 0.0f, out[0], nout[0], 0));
        if (n % 20 == 0)
            learner_reset(&l);
        memcpy(tiles, next, sizeof tiles);
        cmac_read(weights, tiles, out);
    }
    return (double)steps / (progress_now() - t0);
}

int cmd_bench(int argc, char **argv)
{
    long cycles = 5, trials = 5000;
    for (int i = 1; i < argc; i++) {
        const char *v;
        if (!strcmp(argv[i], "--help")) {
            puts("usage: rlarm bench [--cycles N]\n"
                 "Median over 5 repetitions of: case2 training from scratch for N cycles\n"
                 "(default 5), the arm simulation alone and the learner alone.");
            return 0;
        } else if (strcmp(argv[i], "--cycles")) {
            return cli_error(CMD, "unknown option '%s' (see --help)", argv[i]);
        } else if (!(v = cli_value(CMD, argc, argv, &i)) ||
                   cli_long(CMD, "--cycles", v, 1, 1000, &cycles)) {
            return EXIT_BADARG;
        }
    }
    static scenario_t s;
    static preset_t p;
    static float x[LEARN_STATES][RLARM_INPUTS];
    scn_default(&s);
    preset_get("case2", &s, 0, &p);
    double tr[REPS], sim[REPS], learn[REPS];
    const long n = 2000000;
    for (int r = 0; r < REPS; r++) {
        progress_show("bench: repetition %d/%d", r + 1, REPS);
        tr[r] = bench_train(&s, &p, cycles, trials);
        sim[r] = bench_sim(&s, n, x);
        learn[r] = bench_learn(&p, n, x);
    }
    progress_done();
    const double mt = median(tr, REPS), ms = median(sim, REPS), ml = median(learn, REPS);
    printf("training loop (case2, %ld cycles from scratch): %.2f M steps/s  (median of %d; "
           "target >= 2.0, aim 3.5)\n", cycles, mt * 1e-6, REPS);
    printf("  simulation alone (arm_step + checks):        %.2f M steps/s  %.0f ns/step\n",
           ms * 1e-6, 1e9 / ms);
    printf("  learner alone (tiles, read, act, update):    %.2f M steps/s  %.0f ns/step\n",
           ml * 1e-6, 1e9 / ml);
    printf("  split of a training step: simulation %.0f%%, learning %.0f%%, rest %.0f%%\n",
           100.0 * mt / ms, 100.0 * mt / ml, 100.0 * (1.0 - mt / ms - mt / ml));
    return 0;
}
