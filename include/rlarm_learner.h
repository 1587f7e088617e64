/*
 * rlarm_learner.h - the TD(lambda) critic and the Gaussian REINFORCE actor of
 * Sections 5 and 6 (equations 5, 6, 9 and 10), on one CMAC table.
 *
 * One step of the method, as the trainer and the on-line firmware run it:
 *     cmac_tiles(x_t) -> tiles;  cmac_read(tiles) -> out (V, mu_j, sigma_j)
 *     learner_act(out)  -> sampled torques tau_j and eligibilities e   (eq. 9)
 *     the arm moves under the saturated torques: reward r, next state x_{t+1}
 *     eps = learner_td_error(r, V(x_t), V(x_{t+1}), terminal)          (eq. 5)
 *     learner_update(tiles, e, eps)                                    (eqs. 6, 10)
 *
 * Traces. The learner keeps the last queue_len visits (tiles and eligibilities;
 * Section 8.1 keeps 5). The visit j steps back gets the critic trace lambda^j and
 * the actor traces lambda^j e_j, so each update is, for every queued visit,
 *     V weights     += alpha * eps * lambda^j          / K   per tile  (eq. 6)
 *     mu_i weights  += beta  * eps * lambda^j * e_mu_i / K             (eq. 10)
 *     sigma_i wts   += beta  * eps * lambda^j * e_sig_i/ K
 * A state visited twice within the queue is updated twice: accumulating traces.
 *
 * Bounds (not in the paper; PAPER-NOTES: implemented literally the actor diverges).
 * After each update every mu_j weight is clipped to [-mu_max_j/K, +mu_max_j/K] and
 * every sigma_j weight to [sigma_min_j/K, sigma_max_j/K], so that mu_j(x) stays inside
 * joint j's torque range and sigma_j(x) inside [sigma_min_j, sigma_max_j] for every x,
 * visited or not. Each joint has its own bounds, start sigma and actor step: an arm
 * whose joints have different torque limits gets them in each joint's own scale.
 * Setting mu_max = +inf, sigma_min = -inf, sigma_max = +inf gives the literal paper.
 */
#ifndef RLARM_LEARNER_H
#define RLARM_LEARNER_H

#include <stdint.h>
#include "rlarm_config.h"
#include "rlarm_prng.h"

/* Learning constants; learner_default_params gives Section 8.1's and our bounds. */
typedef struct {
    float alpha;        /* critic step on V's output (eq. 6); paper 0.1 */
    float beta[RLARM_JOINTS];       /* actor step on mu_j and sigma_j (eq. 10); paper 0.1 */
    float lambda;                   /* trace decay; paper 0.5 */
    float gamma;                    /* discount (eq. 5); paper 0.95 */
    float sigma_init[RLARM_JOINTS]; /* initial sigma_j(x), Nm; paper 10 */
    float sigma_min[RLARM_JOINTS];  /* lower bound of sigma_j(x), Nm (ours) */
    float sigma_max[RLARM_JOINTS];  /* upper bound of sigma_j(x), Nm (ours) */
    float mu_max[RLARM_JOINTS];     /* bound of |mu_j(x)|, Nm: joint j's torque limit (ours) */
    uint32_t queue_len; /* visits the traces reach, 1..RLARM_QUEUE_MAX; paper 5 */
} learner_params_t;

/* Status codes of learner_params_check. */
#define LEARNER_OK 0
#define LEARNER_E_RATE (-1)   /* alpha or a beta not in [0, 1] */
#define LEARNER_E_LAMBDA (-2) /* lambda not in [0, 1] */
#define LEARNER_E_GAMMA (-3)  /* gamma not in [0, 1] */
#define LEARNER_E_SIGMA (-4)  /* a joint not sigma_min <= sigma_init <= sigma_max, or sigma_min <= 0 when finite */
#define LEARNER_E_MU (-5)     /* a mu_max not > 0 */
#define LEARNER_E_QUEUE (-6)  /* queue_len not in 1..RLARM_QUEUE_MAX */

/* One queued visit. */
typedef struct {
    uint32_t tiles[RLARM_CMAC_K];   /* the visited state's cells */
    float e[2 * RLARM_JOINTS];      /* e_mu_j for j < J, then e_sigma_j (eq. 9) */
} learner_visit_t;

/* The learner; the weights belong to the caller. */
typedef struct {
    learner_params_t p;                      /* constants, checked */
    float *w;                                /* the table: size * RLARM_FUNCS weights */
    uint32_t size;                           /* cells in w */
    learner_visit_t queue[RLARM_QUEUE_MAX];  /* ring of visits */
    uint32_t head;                           /* slot of the newest visit */
    uint32_t count;                          /* visits held, <= p.queue_len */
    float decay[RLARM_QUEUE_MAX];            /* lambda^j for the visit j steps back */
    float lo[2 * RLARM_JOINTS];              /* per-weight lower bounds of mu_j, then sigma_j, Nm / K */
    float hi[2 * RLARM_JOINTS];              /* per-weight upper bounds, the same lanes */
} learner_t;

/* alpha = beta = 0.1, lambda = 0.5, gamma = 0.95, sigma_init = 10, queue 5
 * (Section 8.1); sigma in [0.5, 10] Nm and |mu| <= 20 Nm (ours, measured in README);
 * the same for every joint. */
void learner_default_params(learner_params_t *p);

/* LEARNER_OK, or the LEARNER_E_* code of the first field out of range. */
int learner_params_check(const learner_params_t *p);

/* Attach the table w of `size` cells. With init != 0 also set the Section 8.1
 * start values: V = mu = 0, sigma_j = sigma_init_j (each weight sigma_init_j / K).
 * Returns learner_params_check(p); nothing is touched on error. */
int learner_init(learner_t *l, const learner_params_t *p, float *w, uint32_t size, int init);

/* Start a trial: forget the queued visits (traces are not carried across trials). */
void learner_reset(learner_t *l);

/* Eligibilities of torques tau under out's Gaussians (eq. 9):
 * e_mu = (tau - mu) / sigma^2, e_sigma = ((tau - mu)^2 - sigma^2) / sigma^3. */
void learner_eligibility(const float out[RLARM_FUNCS], const float tau[RLARM_JOINTS],
                         float e[2 * RLARM_JOINTS]);

/* Sample tau_j ~ N(mu_j, sigma_j) from out and give their eligibilities. */
void learner_act(const float out[RLARM_FUNCS], prng_t *g, float tau[RLARM_JOINTS],
                 float e[2 * RLARM_JOINTS]);

/* eq. 5: r + gamma V(x') - V(x), with V(x') taken as 0 when terminal. */
float learner_td_error(const learner_t *l, float r, float v, float v_next, int terminal);

/* Queue the visit (tiles, e) and apply eqs. 6 and 10 with TD error eps to every
 * queued visit, then keep mu and sigma in their bounds. */
void learner_update(learner_t *l, const uint32_t tiles[RLARM_CMAC_K],
                    const float e[2 * RLARM_JOINTS], float eps);

#endif /* RLARM_LEARNER_H */
