/*
 * rlarm_agent.h - one on-line learning agent: the CMAC, the learner, the pending
 * visit and the exploration noise, stepped once per control interval.
 *
 * The trainer's trial loop and the controller's on-line learning step both call
 * agent_step, so the order of the method's operations exists once. At every
 * state x_t the caller gives the reward r_{t-1} of the transition that led to it:
 *
 *   1. tiles(x_t); V(x_t) read from the weights as they stand         (unless TERMINAL)
 *   2. if a visit x_{t-1} is pending: learner_update of it with
 *        eps = r_{t-1} + gamma V(x_t) - V(x_{t-1})                     (eqs. 5, 6, 10)
 *      (V(x_t) = 0 when the transition was terminal)
 *   3. if the trial goes on: read V, mu, sigma at x_t from the weights as just
 *      updated (on-line learning), sample tau ~ N(mu, sigma) and keep x_t's tiles,
 *      eligibilities and V as the pending visit                        (eq. 9)
 *
 * V(x_{t-1}) in step 2 is the value read in step 3 of the call before, after that
 * call's update. The sampled tau is returned unsaturated: the eligibility belongs
 * to the sampled torque, the arm gets the saturated one (PAPER-NOTES).
 *
 * How a trial ends is the `end` argument:
 *   AGENT_GO        x_t is a state of the trial: learn, then act;
 *   AGENT_TERMINAL  the transition to x_t ended the trial (success or collision):
 *                   V(x_t) = 0, x_t is not read (may be NULL), no action;
 *   AGENT_TIMEOUT   the trial is cut off at x_t (Section 8.2's step limit): the
 *                   update bootstraps from V(x_t), no action, no random number.
 * After TERMINAL or TIMEOUT the agent is reset (no pending visit, empty queue);
 * the next call starts a new trial. The first call of a trial ignores r.
 */
#ifndef RLARM_AGENT_H
#define RLARM_AGENT_H

#include <stdint.h>
#include "rlarm_cmac.h"
#include "rlarm_config.h"
#include "rlarm_learner.h"
#include "rlarm_prng.h"

/* How the transition to the state given to agent_step ended. */
#define AGENT_GO 0       /* it did not: learn and act */
#define AGENT_TERMINAL 1 /* success or collision: V(x) = 0, no action */
#define AGENT_TIMEOUT 2  /* the trial is cut off at x: bootstrap, no action */

/* The generator stream of learning (PCG32's sequence selector): the trainer and
 * the on-line controller seed (seed, AGENT_PRNG_STREAM), so one seed gives one
 * run wherever it learns. */
#define AGENT_PRNG_STREAM 54u

/* Status codes of agent_init. */
#define AGENT_OK 0
#define AGENT_E_LAYOUT (-1) /* the layout's size is 0 or above RLARM_CMAC_CAPACITY */
#define AGENT_E_PARAMS (-2) /* learner_params_check refused the constants */

/* The agent; the caller owns it and the weights. */
typedef struct {
    cmac_layout_t layout;            /* the CMAC (cmac_layout_init'ed) */
    learner_t learner;               /* critic and actor; learner.w is the table */
    prng_t prng;                     /* exploration noise; the trainer also draws starts from it */
    uint32_t tiles[RLARM_CMAC_K];    /* the pending visit's cells */
    float e[2 * RLARM_JOINTS];       /* its eligibilities (eq. 9) */
    float v;                         /* its V, read after the latest update */
    uint32_t pending;                /* 1 when a visit awaits its TD update */
} agent_t;

/* Attach the weights w (cmac_weights(L) floats) and constants p; with init != 0
 * set Section 8.1's start values (learner_init). Seeds the noise with
 * prng_seed(seed, AGENT_PRNG_STREAM). AGENT_OK, or an AGENT_E_* code (a is then
 * unusable). */
int agent_init(agent_t *a, const cmac_layout_t *L, const learner_params_t *p, float *w, int init,
               uint64_t seed);

/* Start a new trial: no pending visit, no queued traces. The weights and the
 * generator are kept. */
void agent_reset(agent_t *a);

/* One step at state x (RLARM_INPUTS values; any floats: cmac_tiles clamps them)
 * with reward r of the transition that led to x and end = AGENT_GO, AGENT_TERMINAL
 * or AGENT_TIMEOUT (see above). With AGENT_GO, tau receives the sampled torques;
 * otherwise tau is not written (may be NULL). */
void agent_step(agent_t *a, const float *x, float r, int end, float *tau);

#endif /* RLARM_AGENT_H */
