/*
 * super_study.c - the sensor supervisor (rlarm_super.h) in closed loop: the host
 * arm and ctrl_step on trained tables, from the fixed start set and random starts.
 *
 *   super_study [--random N] [--check] TABLES...
 *
 * 1. Clean runs, supervisor on: every start of every table, float32 and int16; the
 *    false alarms (steps flagged with no fault) and the largest clean residuals of
 *    the supervisor's three tests, as fractions of their tolerances.
 * 2. Each fault class from step ONSET of every start that gets there (first table,
 *    float32): the steps from the onset until CTRL_FAULT_SENSOR (the application
 *    then stops the arm: "safe stop"), and the outcomes with the supervisor on and
 *    off (the same faulty readings, the supervisor disabled).
 * --check fails (exit 1) on any false alarm, fewer than 100,000 clean steps, or a
 * class flagged at fewer than 80% of its starts.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/ctab.h"
#include "io/tables.h"
#include "learn/eval.h"
#include "learn/train.h"
#include "rlarm_ctrl.h"
#include "rlarm_prng.h"

#define ONSET 3 /* the fault starts at this step (the supervisor has a history) */

enum { F_NONE, F_OFF, F_STUCK, F_NOISE, F_GARBAGE, F_SIGN, F_SCALE, F_DELAY, F_NAN,
       F_ZERO_RATE, F_COUNT };
static const char *const fault_name[F_COUNT] = {
    "clean", "off (all zero)", "stuck encoder", "noise (0.05 rad, 0.5 rad/s)",
    "garbage bits", "wrong sign (rates)", "wrong scale (degrees)", "delayed one step",
    "intermittent NaN", "zero rate"};

typedef struct {
    ctrl_instance_t ctrl;
    int fault;               /* F_* */
    int step;                /* steps so far in this run */
    int flagged_at;          /* step of the first CTRL_FAULT_SENSOR, -1 none */
    float prev[RLARM_INPUTS]; /* the true reading of the previous step (delay) */
    float held[RLARM_INPUTS]; /* the reading at the onset (stuck) */
    prng_t g;                /* noise and garbage */
    double max_path, max_jump, max_accel; /* clean residuals / tolerances */
} study_t;

static void corrupt(study_t *s, const float t[RLARM_INPUTS], float x[RLARM_INPUTS])
{
    memcpy(x, t, sizeof(float) * RLARM_INPUTS);
    if (s->step < ONSET || s->fault == F_NONE)
        return;
    const int k = s->step - ONSET;
    switch (s->fault) {
    case F_OFF:
        for (int i = 0; i < RLARM_INPUTS; i++)
            x[i] = 0.0f;
        break;
    case F_STUCK:
        if (k == 0)
            memcpy(s->held, t, sizeof s->held);
        x[0] = s->held[0];
        x[2] = s->held[2];
        break;
    case F_NOISE:
        for (int i = 0; i < RLARM_INPUTS; i++)
            x[i] += (i % 2 ? 0.5f : 0.05f) * prng_gauss(&s->g);
        break;
    case F_GARBAGE: {
        const uint32_t u = prng_u32(&s->g);
        memcpy(&x[prng_u32(&s->g) % RLARM_INPUTS], &u, 4);
        break;
    }
    case F_SIGN:
        x[1] = -t[1];
        x[3] = -t[3];
        break;
    case F_SCALE:
        x[0] = t[0] * 57.29578f;
        x[2] = t[2] * 57.29578f;
        break;
    case F_DELAY:
        memcpy(x, s->prev, sizeof s->prev);
        break;
    case F_NAN:
        if (k % 5 == 0)
            x[prng_u32(&s->g) % RLARM_INPUTS] = NAN;
        break;
    case F_ZERO_RATE:
        x[1] = 0.0f;
        x[3] = 0.0f;
        break;
    default:
        break;
    }
}

/* The clean residuals of the supervisor's tests, as fractions of their tolerances. */
static void residuals(study_t *s, const float x[RLARM_INPUTS])
{
    if (s->step == 0)
        return;
    const double dt = (double)SUPER_DT;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const double th = (double)x[2 * j], th0 = (double)s->prev[2 * j];
        const double w = (double)x[2 * j + 1], w0 = (double)s->prev[2 * j + 1];
        const double d = th - th0;
        s->max_path = fmax(s->max_path, fabs(d - 0.5 * (w + w0) * dt) / (double)SUPER_POS_TOL);
        s->max_jump = fmax(s->max_jump, fabs(d) / dt / (double)SUPER_RATE_LIMIT);
        s->max_accel = fmax(s->max_accel, fabs(w - w0) / dt / (double)SUPER_ACCEL_LIMIT);
    }
}

static int policy(void *ctx, const arm_state_t *st, const double dest[2], double tau[2], double *v)
{
    study_t *s = ctx;
    (void)dest;
    float t[RLARM_INPUTS], x[RLARM_INPUTS], out[RLARM_JOINTS];
    trainer_input(st, t);
    corrupt(s, t, x);
    if (s->fault == F_NONE)
        residuals(s, t);
    const uint32_t flags = ctrl_step(&s->ctrl, x, out);
    memcpy(s->prev, t, sizeof s->prev);
    if (v)
        *v = 0.0;
    tau[0] = out[0];
    tau[1] = out[1];
    if ((flags & CTRL_FAULT_SENSOR) && s->flagged_at < 0) {
        s->flagged_at = s->step;
        if (s->ctrl.super_on)
            return 1; /* the application's safe state: the run ends here */
    }
    s->step++;
    return 0;
}

static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static eval_start_t starts[EVAL_MAX_STARTS];
static ctab_t ct;
static study_t st;

/* One run from start i; returns the outcome: 0 success, 1 collision, 2 timeout, 3 safe stop. */
static int run(const scenario_t *scn, const eval_start_t *start, int fault, int on, int *steps)
{
    eval_result_t r;
    ctrl_reset(&st.ctrl);
    st.ctrl.super_on = (uint32_t)on;
    st.fault = fault;
    st.step = 0;
    st.flagged_at = -1;
    const int rc = eval_run(scn, start, policy, &st, NULL, NULL, &r);
    *steps = st.step;
    if (rc != 0)
        return 3;
    return r.outcome == RL_EV_SUCCESS ? 0 : r.outcome == RL_EV_NONE ? 2 : 1;
}

static int cmp_int(const void *a, const void *b)
{
    return *(const int *)a - *(const int *)b;
}

int main(int argc, char **argv)
{
    int n_random = 0, check = 0, first = 1;
    while (first < argc && !strncmp(argv[first], "--", 2)) {
        if (!strcmp(argv[first], "--check"))
            check = 1;
        else if (!strcmp(argv[first], "--random") && first + 1 < argc)
            n_random = atoi(argv[++first]);
        first++;
    }
    if (first >= argc) {
        fprintf(stderr, "usage: super_study [--random N] [--check] TABLES...\n");
        return 2;
    }
    static scenario_t scn;
    static cspace_t map;
    tbl_meta_t meta;
    char err[512];
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    long clean_steps = 0, false_alarms = 0, clean_runs = 0;
    int n = 0, bad = 0;
    prng_seed(&st.g, 11u, 5u);
    /* 1. clean runs */
    for (int a = first; a < argc; a++) {
        if (tbl_open(argv[a], NULL, &scn, &meta, weights, sizeof weights / sizeof weights[0],
                     err, sizeof err) != 0) {
            fprintf(stderr, "super_study: %s\n", err);
            return 2;
        }
        cspace_build(&map, &scn);
        n = eval_starts(&scn, &map, n_random, 3ul, starts, EVAL_MAX_STARTS);
        for (uint32_t fmt = CTRL_FMT_F32; fmt <= CTRL_FMT_I16; fmt++) {
            ctab_build(&ct, &meta.layout, weights, meta.dt, fmt, CTAB_MU);
            if (ctrl_init(&st.ctrl, &ct.tab, &lim) != CTRL_OK) {
                fprintf(stderr, "super_study: %s: ctrl_init refused the tables\n", argv[a]);
                return 2;
            }
            for (int i = 0; i < n; i++) {
                int steps;
                run(&scn, &starts[i], F_NONE, 1, &steps);
                clean_steps += steps;
                false_alarms += st.flagged_at >= 0;
                clean_runs++;
            }
        }
    }
    printf("super_study: clean: %ld runs, %ld steps (%d tables x float32, int16), %ld false "
           "alarms; largest residuals / tolerance: path %.3f, jump %.3f, rate step %.3f\n",
           clean_runs, clean_steps, argc - first, false_alarms, st.max_path, st.max_jump,
           st.max_accel);
    bad |= false_alarms != 0 || clean_steps < 100000;

    /* 2. fault classes, on the first table in float32 */
    if (tbl_open(argv[first], NULL, &scn, &meta, weights, sizeof weights / sizeof weights[0], err,
                 sizeof err) != 0)
        return 2;
    cspace_build(&map, &scn);
    n = eval_starts(&scn, &map, n_random, 3ul, starts, EVAL_MAX_STARTS);
    ctab_build(&ct, &meta.layout, weights, meta.dt, CTRL_FMT_F32, CTAB_MU);
    if (ctrl_init(&st.ctrl, &ct.tab, &lim) != CTRL_OK)
        return 2;
    printf("| fault (from step %d) | starts | flagged | steps to flag: median / max | with "
           "the supervisor: success / collision / timeout / safe stop | without: success / "
           "collision / timeout |\n|---|---|---|---|---|---|\n", ONSET);
    static int lat[EVAL_MAX_STARTS];
    for (int f = F_OFF; f < F_COUNT; f++) {
        int on[4] = {0, 0, 0, 0}, off[4] = {0, 0, 0, 0}, eligible = 0, flagged = 0;
        prng_seed(&st.g, 100u + (uint64_t)f, 5u);
        for (int i = 0; i < n; i++) {
            int steps, steps_clean;
            /* only starts whose clean run lasts past the onset */
            run(&scn, &starts[i], F_NONE, 0, &steps_clean);
            if (steps_clean <= ONSET)
                continue;
            eligible++;
            const int o = run(&scn, &starts[i], f, 1, &steps);
            on[o]++;
            if (st.flagged_at >= 0)
                lat[flagged++] = st.flagged_at - ONSET;
            off[run(&scn, &starts[i], f, 0, &steps)]++;
        }
        qsort(lat, (size_t)flagged, sizeof lat[0], cmp_int);
        printf("| %s | %d | %d (%.1f%%) | %d / %d | %d / %d / %d / %d | %d / %d / %d |\n",
               fault_name[f], eligible, flagged, eligible ? 100.0 * flagged / eligible : 0.0,
               flagged ? lat[flagged / 2] : -1, flagged ? lat[flagged - 1] : -1, on[0], on[1],
               on[2], on[3], off[0], off[1], off[2]);
        if (flagged < 0.8 * eligible) {
            fprintf(stderr, "super_study: %s flagged at %d of %d starts (want 80%%)\n",
                    fault_name[f], flagged, eligible);
            bad = 1;
        }
    }
    return check && bad ? 1 : 0;
}
