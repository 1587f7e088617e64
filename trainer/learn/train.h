/*
 * train.h - the training loop of Section 8.2: cycles of trials from random
 * collision-free starts at rest, the learner stepping on-line at every control step.
 */
#ifndef RLARM_TRAIN_H
#define RLARM_TRAIN_H

#include <stdint.h>
#include "rlarm_agent.h"
#include "sim/arm.h"
#include "rlarm_cmac.h"
#include "rlarm_goal.h"
#include "rlarm_learner.h"
#include "rlarm_prng.h"

#define TRAIN_CYCLE_TRIALS 5000u /* trials per cycle (Section 8.2), the default of train */
#define TRAIN_MAX_CYCLES 100000  /* the most cycles a run may have */

/* A named CMAC layout and learning constants (Section 8.1: case1, case2). */
typedef struct {
    char name[16];           /* "case1", "case2" */
    cmac_layout_t layout;    /* the CMAC */
    learner_params_t params; /* learning constants */
    goal_geom_t goal;        /* how the goal inputs are made (goal builds; zero elsewhere) */
} preset_t;

/* The three-link preset (build/rlarm3): case2's quantization for each of the three
 * joints (6 inputs), hashed into PRESET_3LINK_SIZE cells unless a size is given. */
#define PRESET_3LINK "case2-3link"
#define PRESET_3LINK_SIZE 262144u

/* The goal preset (build/rlarm-goal, RLARM_GOAL_INPUTS = 2; Section 9.2): case2's
 * joint inputs and two goal inputs, the tip-to-destination error D - tip (GOAL_ENC_ERROR)
 * or D itself (GOAL_ENC_ABS), each in PRESET_GOAL_Q elements over PRESET_GOAL_SPAN m
 * from PRESET_GOAL_LO (3 x 0.32 m over [-0.48, 0.48], the reachable disc's box; larger
 * errors saturate at the edge elements). Without a size: direct when K prod(Q) fits in
 * PRESET_GOAL_SIZE cells (3 elements: 4 x 12^2 x 6^2 x 3^2 = 186,624), else hashed into
 * PRESET_GOAL_SIZE. Each trial draws its destination (trainer_random_dest).
 * Measured (README, "Any destination"; seed 1, greedy success over the reachable goal
 * pairs after 300 cycles): the error 3 elements 97.6%, 4 elements 96.0%, 6 86.8%,
 * 8 55.2%, 2 83.4% (timeouts: too coarse to stop at D); the absolute D 91.4% (4) and
 * 71.6% (6): the error learns faster. */
#define PRESET_GOAL "goal"
#define PRESET_GOAL_SIZE 262144u
#define PRESET_GOAL_LO (-0.48f)
#define PRESET_GOAL_SPAN 0.96f
#define PRESET_GOAL_Q 3u
#define PRESET_GOAL_MAX_Q 64u /* the most elements --goal-q allows */
#define PRESET_GOAL_CYCLES 600u /* train's default cycles in the goal build */

/* Fill p with preset `name` (case1: positions 1.0 rad x Q 6; case2: 0.5 rad x Q 12;
 * velocities 4 rad/s x Q 6 from -12 rad/s; positions from the lower joint limits of s).
 * size = 0 keeps the direct size K*prod(Q) (case2-3link: PRESET_3LINK_SIZE; goal: the
 * rule above); another
 * power of two hashes into it. 0, or -1 when the name or size is not allowed or the
 * preset is for another build than this one (case1, case2: 2 joints; case2-3link: 3;
 * goal: the goal build, and the only preset there). */
int preset_get(const char *name, const scenario_t *s, uint32_t size, preset_t *p);

#if RLARM_GOAL_INPUTS > 0
/* The goal preset's encoding (GOAL_ENC_*) and elements per goal input (1 to
 * PRESET_GOAL_MAX_Q, each PRESET_GOAL_SPAN / q wide) on p's joint inputs, in size
 * cells (0: the preset's rule above). 0, or -1 (a bad value or size). */
int preset_goal_inputs(preset_t *p, uint32_t enc, uint32_t q, uint32_t size);
#endif

/* Outcome counts of some trials. */
typedef struct {
    uint32_t trials, successes, obstacle_hits, limit_hits, timeouts, speed_penalties;
    uint64_t steps;             /* control steps taken */
    double return_sum;          /* sum over trials of the undiscounted return */
    double arrival_speed_sum;   /* sum over successes of sum_j |thjdot|, rad/s */
} train_stats_t;

/* How the trainer moves the arm: arm_step, or a wrapper around it (the benchmark
 * records the steps of training to replay the simulation alone). */
typedef void (*trainer_step_fn)(const scenario_t *s, arm_state_t *st,
                                const double tau[RLARM_JOINTS],
                                int free_arm, rl_event_t *ev);

/* A trainer: the task and the agent that learns it. The weights are the caller's
 * (cmac_weights(layout) floats), attached to agent.learner.w. */
typedef struct {
    const scenario_t *scn;   /* the task */
    trainer_step_fn step;    /* arm_step unless a benchmark wraps it */
    agent_t agent;           /* CMAC, learner, pending visit; agent.prng gives every
                                random number of training (destinations, starts and noise) */
#if RLARM_GOAL_INPUTS > 0
    goal_geom_t goal;        /* the preset's goal inputs */
    scenario_t trial;        /* scn with the current trial's destination */
#endif
} trainer_t;

/* Set up t on preset p and weights w; init != 0 starts from Section 8.1's values.
 * Seeds the generator with (seed, AGENT_PRNG_STREAM). Returns agent_init's code. */
int trainer_init(trainer_t *t, const scenario_t *s, const preset_t *p, float *w, uint64_t seed,
                 int init);

/* A uniformly random collision-free start at rest, not already at the destination. */
void trainer_random_start(const scenario_t *s, prng_t *g, arm_state_t *st);

/* A destination from the free workspace (goal builds): the tip of a uniformly random
 * configuration in the joint box that is collision-free (arm_collides) and whose tip
 * is at least s->goal_margin from every obstacle (scn_dest_clear). So every drawn D is reachable (by that configuration) and
 * at least goal_margin from every obstacle. */
void trainer_random_dest(const scenario_t *s, prng_t *g, double dest[2]);

/* One trial from a random start (trainer_random_start on agent.prng; the goal build
 * first draws the trial's destination with trainer_random_dest on agent.prng); adds
 * its outcome to st. Returns the final event kind (RL_EV_NONE for a timeout). */
rl_event_kind_t trainer_trial(trainer_t *t, train_stats_t *st);

/* One trial from state `start` (the goal build: to t->trial's destination): the
 * agent steps at every control step (AGENT_GO), and once more at the end
 * (AGENT_TERMINAL, or AGENT_TIMEOUT after s->max_steps). Adds its outcome to st and
 * returns its final event kind, as trainer_trial. */
rl_event_kind_t trainer_trial_from(trainer_t *t, const arm_state_t *start, train_stats_t *st);

/* Who learns in an episode: called at each state x with the reward r of the
 * transition that led there and how it ended (AGENT_GO, AGENT_TERMINAL or
 * AGENT_TIMEOUT, as agent_step); with AGENT_GO it writes the torques to apply (the
 * arm saturates them). Returns 0, or non-zero to stop the episode (a failed link). */
typedef int (*trainer_learn_fn)(void *ctx, const float *x, float r, int end, float *tau);

/* The trial loop of Section 8.2 for any learner: from `start` to s->dest, the arm
 * moved by step_fn for at most s->max_steps control steps, learn called at every
 * state (its input trainer_observe(goal, s->dest, ...)) and once more at the end. Adds the outcome to st and sets *end to the final event
 * kind (RL_EV_NONE for a timeout). 0, or learn's non-zero code (st then counts the
 * trial but not its outcome). trainer_trial_from is this with the trainer's agent. */
int trainer_episode(const scenario_t *s, const goal_geom_t *goal, trainer_step_fn step_fn,
                    const arm_state_t *start,
                    trainer_learn_fn learn, void *ctx, train_stats_t *st, rl_event_kind_t *end);

/* n trials (one cycle is TRAIN_CYCLE_TRIALS). */
void trainer_cycle(trainer_t *t, uint32_t n, train_stats_t *st);

/* Sum over the joints of |thdot_j| (rad/s): the arrival speed. */
double trainer_speed(const arm_state_t *s);

/* The float joint inputs of a joint state: x[0..RLARM_STATE) = (th1, th1dot, th2,
 * th2dot[, th3, th3dot]); the goal inputs after them are left alone. */
void trainer_input(const arm_state_t *s, float x[RLARM_INPUTS]);

/* The whole CMAC input at joint state s for destination dest (m): trainer_input, and
 * in goal builds goal_inputs(goal, (float) dest, x), the controller's own function,
 * so that trainer and MCU compute the same bits. goal is not read elsewhere (may be
 * NULL). */
void trainer_observe(const goal_geom_t *goal, const double dest[2], const arm_state_t *s,
                     float x[RLARM_INPUTS]);

#endif /* RLARM_TRAIN_H */
