/*
 * eval.h - evaluation of a policy from a fixed, documented set of start states.
 *
 * The fixed set: the centres of a 20 x 20 grid (three joints: 10 x 10 x 10) over
 * the joint box that are collision-free and not already at the destination (named
 * gridNNN, row-major in theta1 then theta2 ...), and the two motions of Section 8.4: motion1 "between
 * B and C in the top right" and motion2 "below C on the right". Optionally N
 * random starts (randNNNN) drawn as in training from a given seed. Each start is
 * labelled reachable or trapped by the configuration-space map.
 */
#ifndef RLARM_EVAL_H
#define RLARM_EVAL_H

#include "rlarm_cmac.h"
#include "sim/arm.h"
#include "sim/cspace.h"

#define EVAL_GRID (RLARM_JOINTS == 2 ? 20 : 10)
#define EVAL_MAX_STARTS 4096
/* The generator stream of random starts outside training (eval_starts, pil --learn). */
#define EVAL_PRNG_STREAM 77u

/* One start state, at rest. */
typedef struct {
    char name[16];     /* gridNNN, motion1, motion2, randNNNN */
    double th[RLARM_JOINTS]; /* rad */
    cs_label_t label;  /* CS_REACHABLE or CS_TRAPPED */
} eval_start_t;

/* Gives the torques (Nm) to apply in state s, and optionally the critic's V there
 * (may be NULL). Returns 0, or non-zero to abort the run (a failed link). */
typedef int (*eval_policy_fn)(void *ctx, const arm_state_t *s, double tau[RLARM_JOINTS],
                              double *v);

/* The greedy policy of a table: tau_j = mu_j(x), no sampling (saturated by the arm). */
typedef struct {
    const cmac_layout_t *layout; /* the CMAC */
    const float *w;              /* its weights */
} eval_greedy_t;
int eval_greedy(void *ctx, const arm_state_t *s, double tau[RLARM_JOINTS], double *v);

/* The outcome of one start. */
typedef struct {
    rl_event_kind_t outcome; /* RL_EV_SUCCESS, RL_EV_OBSTACLE, RL_EV_LIMIT, or RL_EV_NONE = timeout */
    int steps;               /* control steps taken */
    double arrival_speed;    /* sum_j |thjdot| at success, rad/s */
    double torque_change;    /* mean over steps of sum_j |dtau_j|, Nm: chattering (Section 9.3) */
} eval_result_t;

/* The fixed set, then n_random random starts from seed; returns the count (<= max). */
int eval_starts(const scenario_t *s, const cspace_t *map, int n_random, unsigned long seed,
                eval_start_t *out, int max);

/* Sees every step of a run: the state before the step, the torques the arm gets
 * and V there, event "none"; then once the final state with zero torques, V there
 * and the outcome name. t = step * dt, s. (io/csv.h writes it as a trace file.) */
typedef void (*eval_trace_fn)(void *ctx, int step, double t, const arm_state_t *s,
                              const double tau[RLARM_JOINTS], double v, const char *event);

/* Run the policy from one start for at most s->max_steps steps; trace (may be NULL)
 * sees every step. Returns the policy's non-zero code if it aborted, else 0. */
int eval_run(const scenario_t *s, const eval_start_t *start, eval_policy_fn policy, void *ctx,
             eval_trace_fn trace, void *trace_ctx, eval_result_t *res);

/* Counts over the starts of a set (every start, or only the reachable ones): the
 * rates the README and the summaries give are these. */
typedef struct {
    int n, success, collision, timeout; /* starts, and how they ended */
    double steps, speed, change;        /* sums over the successes of steps,
                                           arrival_speed and torque_change */
} eval_tally_t;

/* Tally the n results of starts st; only_reachable != 0 counts the CS_REACHABLE ones. */
void eval_tally(const eval_start_t *st, const eval_result_t *res, int n, int only_reachable,
                eval_tally_t *t);

/* Outcome name: success, collision or timeout. */
const char *eval_outcome_name(rl_event_kind_t k);

#endif /* RLARM_EVAL_H */
