/* agent.c - the on-line learning step, in the one order of rlarm_agent.h. */
#include "rlarm_agent.h"

int agent_init(agent_t *a, const cmac_layout_t *L, const learner_params_t *p, float *w, int init,
               uint64_t seed)
{
    if (L->size == 0u || L->size > RLARM_CMAC_CAPACITY)
        return AGENT_E_LAYOUT;
    if (learner_init(&a->learner, p, w, L->size, init) != LEARNER_OK)
        return AGENT_E_PARAMS;
    a->layout = *L;
    prng_seed(&a->prng, seed, AGENT_PRNG_STREAM);
    agent_reset(a);
    return AGENT_OK;
}

void agent_reset(agent_t *a)
{
    a->pending = 0u;
    learner_reset(&a->learner);
}

/* V at tiles t: the V column of cmac_read, in its order and from its start value,
 * so that it is bit-equal to cmac_read's out[RLARM_F_V]. */
static float read_v(const float *w, const uint32_t t[RLARM_CMAC_K])
{
    float v = 0.0f;
    for (int k = 0; k < RLARM_CMAC_K; k++)
        v += w[t[k] * (uint32_t)RLARM_FUNCS + RLARM_F_V];
    return v;
}

void agent_step(agent_t *a, const float *x, float r, int end, float *tau)
{
    learner_t *l = &a->learner;
    uint32_t tiles[RLARM_CMAC_K];
    float v_next = 0.0f;
    if (end != AGENT_TERMINAL) {
        cmac_tiles(&a->layout, x, tiles);
        v_next = read_v(l->w, tiles);
    }
    if (a->pending)
        learner_update(l, a->tiles, a->e,
                       learner_td_error(l, r, a->v, v_next, end == AGENT_TERMINAL));
    if (end != AGENT_GO) {
        agent_reset(a);
        return;
    }
    float out[RLARM_FUNCS];
    cmac_read(l->w, tiles, out);
    learner_act(out, &a->prng, tau, a->e);
    for (int k = 0; k < RLARM_CMAC_K; k++)
        a->tiles[k] = tiles[k];
    a->v = out[RLARM_F_V];
    a->pending = 1u;
}
