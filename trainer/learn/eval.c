/* eval.c - greedy evaluation from a fixed start set (see eval.h). */
#include "learn/eval.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include "learn/train.h"
#include "sim/scenario_check.h"

/* Section 8.4's two motions: tip (0.36, 0.20) between B and C in the top right, and
 * tip (0.30, -0.15) below C on the right, each at an IK solution that is free. With
 * three links the same configurations with links 2 and 3 in line (theta3 = 0): the
 * two make the paper's 0.25 m link 2, so the tip is at the same place. */
#if RLARM_JOINTS == 2
static const eval_start_t motions[2] = {
    {.name = "motion1", .th = {2.643, 1.080}, .label = CS_REACHABLE},
    {.name = "motion2", .th = {1.948, 1.596}, .label = CS_REACHABLE},
};
#else
static const eval_start_t motions[2] = {
    {"motion1", {2.643, 1.080, 0.0}, CS_REACHABLE},
    {"motion2", {1.948, 1.596, 0.0}, CS_REACHABLE},
};
#endif

int eval_greedy(void *ctx, const arm_state_t *s, const double dest[2], double tau[RLARM_JOINTS],
                double *v)
{
    const eval_greedy_t *g = ctx;
    float x[RLARM_INPUTS], out[RLARM_FUNCS];
    uint32_t tiles[RLARM_CMAC_K];
    trainer_observe(g->goal, dest, s, x);
    cmac_tiles(g->layout, x, tiles);
    cmac_read(g->w, tiles, out);
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = out[RLARM_F_MU(j)];
    if (v)
        *v = out[RLARM_F_V];
    return 0;
}

static int add_start(const scenario_t *s, const cspace_t *map, const char *name,
                     const double th[RLARM_JOINTS], eval_start_t *out, int n, int max)
{
    if (n >= max || !arm_start_ok(s, th))
        return n;
    eval_start_t *e = &out[n];
    memset(e->name, 0, sizeof e->name);
    strncpy(e->name, name, sizeof e->name - 1);
    for (int j = 0; j < RLARM_JOINTS; j++)
        e->th[j] = th[j];
    e->label = cspace_label(map, th) == CS_REACHABLE ? CS_REACHABLE : CS_TRAPPED;
#if RLARM_GOAL_INPUTS > 0
    for (int i = 0; i < 2; i++)
        e->dest[i] = e->first[i] = s->dest[i];
    e->jump = 0;
#endif
    return n + 1;
}

int eval_starts(const scenario_t *s, const cspace_t *map, int n_random, unsigned long seed,
                eval_start_t *out, int max)
{
    int n = 0;
    char name[16];
    int cells = 1;
    for (int j = 0; j < RLARM_JOINTS; j++)
        cells *= EVAL_GRID;
    for (int c = 0; c < cells; c++) {
        double th[RLARM_JOINTS];
        /* c in base EVAL_GRID, theta1 the most significant digit */
        for (int j = RLARM_JOINTS - 1, r = c; j >= 0; j--, r /= EVAL_GRID)
            th[j] = s->th_min[j] + (s->th_max[j] - s->th_min[j]) * (r % EVAL_GRID + 0.5) / EVAL_GRID;
        snprintf(name, sizeof name, "grid%03d", c);
        n = add_start(s, map, name, th, out, n, max);
    }
    for (int m = 0; m < 2; m++)
        n = add_start(s, map, motions[m].name, motions[m].th, out, n, max);
    prng_t g;
    prng_seed(&g, seed, EVAL_PRNG_STREAM);
    for (int r = 0; r < n_random && n < max; r++) {
        arm_state_t st;
        trainer_random_start(s, &g, &st);
        snprintf(name, sizeof name, "rand%04d", r);
        n = add_start(s, map, name, st.th, out, n, max);
    }
    return n;
}

#if RLARM_GOAL_INPUTS > 0
/* Pair n: a random start for destination d (labelled by the map of d), named name. */
static int add_pair(const scenario_t *s, cspace_t *map, prng_t *g, const double d[2],
                    const char *name, eval_start_t *out, int n, int max)
{
    scenario_t task = *s;
    arm_state_t st;
    task.dest[0] = d[0];
    task.dest[1] = d[1];
    cspace_set_dest(map, &task);
    trainer_random_start(&task, g, &st);
    return add_start(&task, map, name, st.th, out, n, max);
}

/* 1 when training could draw d: in reach, clear of the obstacles by goal_margin, and
 * the tip of some collision-free configuration in the joint box (an IK solution). */
static int grid_dest_ok(const scenario_t *s, const double d[2])
{
    double sol[2][2];
    rl_event_t ev;
    if (!scn_dest_clear(s, d) || arm_ik(s, d, sol) <= 0)
        return 0;
    for (int k = 0; k < 2; k++)
        if (!arm_collides(s, sol[k], &ev))
            return 1;
    return 0;
}

/* The grid pairs' names, "dCCC_K", fit the 15 characters of a start's name. */
RLARM_STATIC_ASSERT(EVAL_GOAL_GRID_N * EVAL_GOAL_GRID_N <= 1000 && EVAL_GOAL_GRID_STARTS <= 10,
                    grid_names_fit);

int eval_goal_pairs(const scenario_t *s, cspace_t *map, int jump, eval_start_t *out, int max,
                    int *n_pairs)
{
    char name[16];
    prng_t g;
    int n = 0;
    prng_seed(&g, EVAL_GOAL_SEED, EVAL_PRNG_STREAM);
    for (int r = 0; r < EVAL_GOAL_PAIRS; r++) {
        double d[2];
        trainer_random_dest(s, &g, d);
        snprintf(name, sizeof name, "pair%04d", r);
        n = add_pair(s, map, &g, d, name, out, n, max);
    }
    *n_pairs = n;
    if (jump > 0) {
        for (int i = 0; i < n; i++) {
            const eval_start_t *next = &out[(i + 1) % n];
            out[i].first[0] = next->dest[0];
            out[i].first[1] = next->dest[1];
            out[i].jump = jump;
        }
        return n;
    }
    for (int c = 0; c < EVAL_GOAL_GRID_N * EVAL_GOAL_GRID_N; c++) {
        const double half = 0.5 * (EVAL_GOAL_GRID_N - 1);
        const int col = c % EVAL_GOAL_GRID_N, row = c / EVAL_GOAL_GRID_N;
        const double d[2] = {(col - half) * EVAL_GOAL_GRID_STEP, (row - half) * EVAL_GOAL_GRID_STEP};
        if (!grid_dest_ok(s, d))
            continue;
        for (int k = 0; k < EVAL_GOAL_GRID_STARTS; k++) {
            /* c < 1000 and k < 10 (asserted at file scope): the modulo only tells the
             * compiler that the name fits */
            snprintf(name, sizeof name, "d%03u_%u", (unsigned)c % 1000u, (unsigned)k % 10u);
            n = add_pair(s, map, &g, d, name, out, n, max);
        }
    }
    return n;
}
#endif

void eval_tally(const eval_start_t *st, const eval_result_t *res, int n, int only_reachable,
                eval_tally_t *t)
{
    memset(t, 0, sizeof *t);
    for (int i = 0; i < n; i++) {
        if (only_reachable && st[i].label != CS_REACHABLE)
            continue;
        t->n++;
        if (res[i].outcome == RL_EV_SUCCESS) {
            t->success++;
            t->steps += res[i].steps;
            t->speed += res[i].arrival_speed;
            t->change += res[i].torque_change;
        } else if (res[i].outcome == RL_EV_NONE) {
            t->timeout++;
        } else {
            t->collision++;
        }
    }
}

const char *eval_outcome_name(rl_event_kind_t k)
{
    switch (k) {
    case RL_EV_SUCCESS:
        return "success";
    case RL_EV_OBSTACLE:
    case RL_EV_LIMIT:
        return "collision";
    default:
        return "timeout";
    }
}

int eval_run(const scenario_t *s, const eval_start_t *start, eval_policy_fn policy, void *ctx,
             eval_trace_fn trace, void *trace_ctx, eval_result_t *res)
{
    arm_state_t st;
    rl_event_t ev = {RL_EV_NONE, 0, {0.0f}};
    double tau[RLARM_JOINTS] = {0.0}, prev[RLARM_JOINTS] = {0.0}, v = 0.0, change = 0.0;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        st.th[j] = start->th[j];
        st.thd[j] = 0.0;
    }
#if RLARM_GOAL_INPUTS > 0
    /* the pair's task: the scenario with its destination (first, before a jump) */
    scenario_t task = *s;
    const int jump = start->jump;
    for (int i = 0; i < 2; i++)
        task.dest[i] = jump > 0 ? start->first[i] : start->dest[i];
    s = &task;
#else
    const int jump = 0;
#endif
    int step = 0;
    res->outcome = RL_EV_NONE;
    res->arrival_speed = 0.0;
    for (; step < s->max_steps; step++) {
#if RLARM_GOAL_INPUTS > 0
        if (jump > 0 && step == jump)
            for (int i = 0; i < 2; i++)
                task.dest[i] = start->dest[i];
#endif
        const int rc = policy(ctx, &st, s->dest, tau, &v);
        if (rc != 0)
            return rc;
        /* The trace and the chattering measure show what the arm applies. */
        arm_saturate(s, tau, tau);
        for (int j = 0; j < RLARM_JOINTS; j++) {
            if (step > 0)
                change += fabs(tau[j] - prev[j]);
            prev[j] = tau[j];
        }
        if (trace)
            trace(trace_ctx, step, step * s->dt, &st, tau, v, "none");
        arm_step(s, &st, tau, 0, &ev);
        if (ev.kind == RL_EV_SUCCESS && step < jump)
            ev.kind = RL_EV_NONE; /* at the first destination before the jump: go on */
        if (reward_terminal(ev.kind)) {
            step++;
            break;
        }
    }
    res->outcome = reward_terminal(ev.kind) ? ev.kind : RL_EV_NONE;
    res->steps = step;
    res->torque_change = step > 1 ? change / (step - 1) : 0.0;
    if (res->outcome == RL_EV_SUCCESS)
        res->arrival_speed = trainer_speed(&st);
    if (trace) {
        const double zero[RLARM_JOINTS] = {0.0};
        double vend = 0.0, ignored[RLARM_JOINTS];
        policy(ctx, &st, s->dest, ignored, &vend);
        trace(trace_ctx, step, step * s->dt, &st, zero, vend, eval_outcome_name(res->outcome));
    }
    return 0;
}
