/* learner.c - TD(lambda) critic and Gaussian REINFORCE actor (see rlarm_learner.h). */
#include "rlarm_learner.h"

#include <math.h>
#include "rlarm_cmac.h"

void learner_default_params(learner_params_t *p)
{
    p->alpha = 0.1f;
    p->lambda = 0.5f;
    p->gamma = 0.95f;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        p->beta[j] = 0.1f;
        p->sigma_init[j] = 10.0f;
        p->sigma_min[j] = 0.5f;
        p->sigma_max[j] = 10.0f;
        p->mu_max[j] = 20.0f;
    }
    p->queue_len = 5u;
}

static int in_unit(float x)
{
    return x >= 0.0f && x <= 1.0f;
}

int learner_params_check(const learner_params_t *p)
{
    if (!in_unit(p->alpha))
        return LEARNER_E_RATE;
    for (int j = 0; j < RLARM_JOINTS; j++)
        if (!in_unit(p->beta[j]))
            return LEARNER_E_RATE;
    if (!in_unit(p->lambda))
        return LEARNER_E_LAMBDA;
    if (!in_unit(p->gamma))
        return LEARNER_E_GAMMA;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        /* Written so that NaN fails; -inf..+inf (the literal paper) passes. */
        const float s0 = p->sigma_init[j], lo = p->sigma_min[j], hi = p->sigma_max[j];
        if (!(s0 > 0.0f && isfinite(s0) && lo <= s0 && s0 <= hi) || (isfinite(lo) && !(lo > 0.0f)))
            return LEARNER_E_SIGMA;
    }
    for (int j = 0; j < RLARM_JOINTS; j++)
        if (!(p->mu_max[j] > 0.0f))
            return LEARNER_E_MU;
    if (p->queue_len < 1u || p->queue_len > RLARM_QUEUE_MAX)
        return LEARNER_E_QUEUE;
    return LEARNER_OK;
}

int learner_init(learner_t *l, const learner_params_t *p, float *w, uint32_t size, int init)
{
    const int rc = learner_params_check(p);
    if (rc != LEARNER_OK)
        return rc;
    const float k = (float)RLARM_CMAC_K;
    l->p = *p;
    l->w = w;
    l->size = size;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        l->lo[j] = -p->mu_max[j] / k;
        l->hi[j] = p->mu_max[j] / k;
        l->lo[RLARM_JOINTS + j] = p->sigma_min[j] / k;
        l->hi[RLARM_JOINTS + j] = p->sigma_max[j] / k;
    }
    float d = 1.0f;
    for (uint32_t j = 0; j < RLARM_QUEUE_MAX; j++) {
        l->decay[j] = d;
        d *= p->lambda;
    }
    if (init) {
        for (uint32_t c = 0; c < size; c++) {
            float *cell = w + c * (uint32_t)RLARM_FUNCS;
            for (int f = 0; f < RLARM_FUNCS; f++)
                cell[f] = f >= RLARM_F_SIGMA(0) ? p->sigma_init[f - RLARM_F_SIGMA(0)] / k : 0.0f;
        }
    }
    learner_reset(l);
    return LEARNER_OK;
}

void learner_reset(learner_t *l)
{
    l->head = 0u;
    l->count = 0u;
}

void learner_eligibility(const float out[RLARM_FUNCS], const float tau[RLARM_JOINTS],
                         float e[2 * RLARM_JOINTS])
{
    /* the 2J quotients as one loop over lanes: one vector division */
    float num[2 * RLARM_JOINTS], den[2 * RLARM_JOINTS];
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const float mu = out[RLARM_F_MU(j)];
        const float sigma = out[RLARM_F_SIGMA(j)];
        const float d = tau[j] - mu;
        const float s2 = sigma * sigma;
        num[j] = d; /* d ln g / d mu = d / s2    (eq. 9) */
        den[j] = s2;
        num[RLARM_JOINTS + j] = d * d - s2; /* d ln g / d sigma = (d^2 - s2) / (s2 sigma) */
        den[RLARM_JOINTS + j] = s2 * sigma;
    }
    for (int i = 0; i < 2 * RLARM_JOINTS; i++)
        e[i] = num[i] / den[i];
}

void learner_act(const float out[RLARM_FUNCS], prng_t *g, float tau[RLARM_JOINTS],
                 float e[2 * RLARM_JOINTS])
{
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = out[RLARM_F_MU(j)] + out[RLARM_F_SIGMA(j)] * prng_gauss(g);
    learner_eligibility(out, tau, e);
}

float learner_td_error(const learner_t *l, float r, float v, float v_next, int terminal)
{
    return r + (terminal ? 0.0f : l->p.gamma * v_next) - v;
}

/* Two selects, which compile to maxss/minss (no branch); NaN gives lo. */
static float clampf(float x, float lo, float hi)
{
    const float a = x > lo ? x : lo;
    return a < hi ? a : hi;
}

/* Per-lane bounds of a cell's 2J actor weights: mu's, then sigma's. */
typedef struct {
    float lo[2 * RLARM_JOINTS], hi[2 * RLARM_JOINTS];
} actor_bounds_t;

/* Eqs. 6 and 10 for one queued visit with trace factor d = lambda^j. The steps are
 * worked out once per visit: the weights could alias v as far as the compiler knows.
 * The actor's 2J weights of a cell are contiguous (RLARM_F_MU, RLARM_F_SIGMA) and
 * get the same add-and-clamp, so they are one loop over lanes with per-lane steps
 * and bounds, which the compiler can do as one vector operation per cell. */
static void update_visit(learner_t *l, const learner_visit_t *v, const actor_bounds_t *b,
                         float eps, float d)
{
    const float inv_k = 1.0f / (float)RLARM_CMAC_K;
    const float dv = l->p.alpha * eps * d * inv_k;
    float step[2 * RLARM_JOINTS];
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const float da = l->p.beta[j] * eps * d * inv_k;
        step[j] = da * v->e[j];
        step[RLARM_JOINTS + j] = da * v->e[RLARM_JOINTS + j];
    }
    for (int k = 0; k < RLARM_CMAC_K; k++) {
        float *cell = l->w + v->tiles[k] * (uint32_t)RLARM_FUNCS;
        float *actor = cell + RLARM_F_MU(0);
        cell[RLARM_F_V] += dv;
        for (int i = 0; i < 2 * RLARM_JOINTS; i++)
            actor[i] = clampf(actor[i] + step[i], b->lo[i], b->hi[i]);
    }
}

void learner_update(learner_t *l, const uint32_t tiles[RLARM_CMAC_K],
                    const float e[2 * RLARM_JOINTS], float eps)
{
    const uint32_t n = l->p.queue_len;
    l->head = l->head + 1u < n ? l->head + 1u : 0u;
    learner_visit_t *v = &l->queue[l->head];
    for (int k = 0; k < RLARM_CMAC_K; k++)
        v->tiles[k] = tiles[k] < l->size ? tiles[k] : l->size - 1u;
    for (int i = 0; i < 2 * RLARM_JOINTS; i++)
        v->e[i] = e[i];
    if (l->count < n)
        l->count++;
    actor_bounds_t b;
    for (int i = 0; i < 2 * RLARM_JOINTS; i++) {
        b.lo[i] = l->lo[i];
        b.hi[i] = l->hi[i];
    }
    /* newest first: slot head, head - 1, ... wrapping (no division on this hot path) */
    uint32_t slot = l->head;
    for (uint32_t j = 0; j < l->count; j++) {
        update_visit(l, &l->queue[slot], &b, eps, l->decay[j]);
        slot = slot ? slot - 1u : n - 1u;
    }
}
