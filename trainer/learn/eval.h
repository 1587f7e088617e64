/*
 * eval.h - evaluation of a policy from a fixed, documented set of start states.
 *
 * The fixed set: the centres of a 20 x 20 grid (three joints: 10 x 10 x 10) over
 * the joint box that are collision-free and not already at the destination (named
 * gridNNN, row-major in theta1 then theta2 ...), and the two motions of Section 8.4: motion1 "between
 * B and C in the top right" and motion2 "below C on the right". Optionally N
 * random starts (randNNNN) drawn as in training from a given seed. Each start is
 * labelled reachable or trapped by the configuration-space map.
 *
 * Goal builds (RLARM_GOAL_INPUTS > 0) evaluate (start, D) pairs instead: every start
 * carries its destination (eval_starts gives the scenario's D to every start, for
 * `eval --dest`), and eval_goal_pairs makes the goal evaluation set (below).
 */
#ifndef RLARM_EVAL_H
#define RLARM_EVAL_H

#include "rlarm_cmac.h"
#include "rlarm_goal.h"
#include "sim/arm.h"
#include "sim/cspace.h"

#define EVAL_GRID (RLARM_JOINTS == 2 ? 20 : 10)
/* the goal build's set (eval_goal_pairs) is larger than the fixed set */
#define EVAL_MAX_STARTS (RLARM_GOAL_INPUTS > 0 ? 8192 : 4096)
/* The generator stream of random starts outside training (eval_starts, pil --learn). */
#define EVAL_PRNG_STREAM 77u

/* One start state, at rest (goal builds: with its destination). */
typedef struct {
    char name[16];     /* gridNNN, motion1, motion2, randNNNN; goal pairs pairNNNN, dNNN_K */
    double th[RLARM_JOINTS]; /* rad */
    cs_label_t label;  /* CS_REACHABLE or CS_TRAPPED (for dest) */
#if RLARM_GOAL_INPUTS > 0
    double dest[2];    /* the destination D, m */
    double first[2];   /* with jump > 0: the destination of steps 0 .. jump - 1 */
    int jump;          /* 0, or the step at which D jumps from first to dest */
#endif
} eval_start_t;

/* Gives the torques (Nm) to apply in state s when the destination is dest (m), and
 * optionally the critic's V there (may be NULL). Returns 0, or non-zero to abort the
 * run (a failed link). */
typedef int (*eval_policy_fn)(void *ctx, const arm_state_t *s, const double dest[2],
                              double tau[RLARM_JOINTS], double *v);

/* The greedy policy of a table: tau_j = mu_j(x), no sampling (saturated by the arm). */
typedef struct {
    const cmac_layout_t *layout; /* the CMAC */
    const float *w;              /* its weights */
    const goal_geom_t *goal;     /* the tables' goal inputs (read in goal builds only) */
} eval_greedy_t;
int eval_greedy(void *ctx, const arm_state_t *s, const double dest[2], double tau[RLARM_JOINTS],
                double *v);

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

/* The goal evaluation set (below) */
#define EVAL_GOAL_PAIRS 1000
#define EVAL_GOAL_SEED 3ul
#define EVAL_GOAL_GRID_N 25
#define EVAL_GOAL_GRID_STEP 0.04
#define EVAL_GOAL_GRID_STARTS 8

#if RLARM_GOAL_INPUTS > 0
/* The goal evaluation set, fixed and documented (README, "Any destination"):
 *   pairNNNN  EVAL_GOAL_PAIRS random pairs from seed EVAL_GOAL_SEED (stream
 *             EVAL_PRNG_STREAM): D by trainer_random_dest (training's rule), then a
 *             start by trainer_random_start for that D;
 *   dNNN_K    the destination grid: the points of an EVAL_GOAL_GRID_N x
 *             EVAL_GOAL_GRID_N grid of step EVAL_GOAL_GRID_STEP m centred on the
 *             shoulder that training could draw (within reach, an IK solution in the
 *             joint box collision-free, scn_dest_clear), NNN their index, row-major
 *             from the bottom left; each from EVAL_GOAL_GRID_STARTS random starts
 *             (K), drawn after the pairs from the same generator.
 * Each pair is labelled by the configuration-space map of its D (map is rebuilt
 * for each: cspace_set_dest). With jump > 0 (`eval --jump`) the set is the random
 * pairs only, each starting toward the next pair's D (the last: the first's) and
 * jumping to its own at step jump. Returns the count (<= max); *n_pairs gets the
 * random pairs' count (the grid follows them). */
int eval_goal_pairs(const scenario_t *s, cspace_t *map, int jump, eval_start_t *out, int max,
                    int *n_pairs);
#endif

/* Sees every step of a run: the state before the step, the torques the arm gets
 * and V there, event "none"; then once the final state with zero torques, V there
 * and the outcome name. t = step * dt, s. (io/csv.h writes it as a trace file.) */
typedef void (*eval_trace_fn)(void *ctx, int step, double t, const arm_state_t *s,
                              const double tau[RLARM_JOINTS], double v, const char *event);

/* Run the policy from one start for at most s->max_steps steps; trace (may be NULL)
 * sees every step. Goal builds: toward the start's destination (s->dest is not
 * used); with a jump, the destination is start->first before step start->jump, and
 * an arrival there does not end the run (the arm is to go on to the final D).
 * Returns the policy's non-zero code if it aborted, else 0. */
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
