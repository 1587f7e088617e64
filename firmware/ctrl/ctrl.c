/* ctrl.c - the freestanding control loop (see rlarm_ctrl.h for the exact step). */
#include "rlarm_ctrl.h"

#include <stddef.h>

/* Finite float test without libm: NaN fails every comparison, infinities fail the
 * bound. */
static int finite_f(float v)
{
    return v >= -3.402823466e38f && v <= 3.402823466e38f;
}

void ctrl_limits_default(ctrl_limits_t *lim)
{
    static const float th_min[2] = {RLARM_CTRL_TH1_MIN, RLARM_CTRL_TH2_MIN};
    static const float th_max[2] = {RLARM_CTRL_TH1_MAX, RLARM_CTRL_TH2_MAX};
    for (int j = 0; j < RLARM_JOINTS; j++) {
        /* Joints beyond the second (a longer arm) get the second joint's box. */
        lim->th_min[j] = th_min[j < 2 ? j : 1];
        lim->th_max[j] = th_max[j < 2 ? j : 1];
    }
    lim->rate_max = RLARM_CTRL_RATE_MAX;
    lim->torque_max = RLARM_CTRL_TORQUE_MAX;
}

static int tables_ok(const ctrl_tables_t *tab, uint32_t need_all)
{
    if (tab->version != CTRL_TABLES_VERSION)
        return 0;
    for (int f = 0; f < RLARM_FUNCS; f++) {
        const int is_mu = f >= RLARM_F_MU(0) && f <= RLARM_F_MU(RLARM_JOINTS - 1);
        if (!is_mu && !need_all)
            continue;
        if (tab->format == CTRL_FMT_F32) {
            if (tab->f32[f] == NULL)
                return 0;
        } else if (tab->format == CTRL_FMT_I16) {
            if (tab->i16[f] == NULL || !finite_f(tab->scale[f]) || !(tab->scale[f] > 0.0f))
                return 0;
        } else {
            return 0;
        }
    }
    return 1;
}

int ctrl_init(ctrl_instance_t *c, const ctrl_tables_t *tab, const ctrl_limits_t *lim)
{
    if (cmac_layout_init(&c->layout, tab->lo, tab->width, tab->q, tab->size) != CMAC_OK)
        return CTRL_E_LAYOUT;
    if (c->layout.hashed != tab->hashed)
        return CTRL_E_HASHED;
    if (!tables_ok(tab, 0))
        return CTRL_E_FORMAT;
    for (int j = 0; j < RLARM_JOINTS; j++)
        if (!finite_f(lim->th_min[j]) || !finite_f(lim->th_max[j]) ||
            !(lim->th_min[j] <= lim->th_max[j]))
            return CTRL_E_LIMITS;
    if (!finite_f(lim->rate_max) || !(lim->rate_max > 0.0f) || !finite_f(lim->torque_max) ||
        !(lim->torque_max > 0.0f))
        return CTRL_E_LIMITS;
    c->tab = tab;
    c->lim = *lim;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        c->in_lo[2 * j] = lim->th_min[j];
        c->in_hi[2 * j] = lim->th_max[j];
        c->in_lo[2 * j + 1] = -lim->rate_max;
        c->in_hi[2 * j + 1] = lim->rate_max;
    }
#if RLARM_CTRL_LEARN
    c->w = NULL;
#endif
    ctrl_reset(c);
    return CTRL_OK;
}

void ctrl_reset(ctrl_instance_t *c)
{
    c->steps = 0;
    c->faults = 0;
    c->last_fault = 0;
#if RLARM_CTRL_LEARN
    c->have_prev = 0;
    if (c->w != NULL)
        learner_reset(&c->learner);
#endif
}

/* The fault flags of input x: a fixed loop of comparisons, no early exit. */
static uint32_t check_input(const ctrl_instance_t *c, const float x[RLARM_INPUTS])
{
    uint32_t nonfinite = 0, range = 0;
    for (int i = 0; i < RLARM_INPUTS; i++) {
        nonfinite |= (uint32_t)!finite_f(x[i]);
        range |= (uint32_t)!(x[i] >= c->in_lo[i] && x[i] <= c->in_hi[i]);
    }
    return (nonfinite ? CTRL_FAULT_NONFINITE : 0u) | (range ? CTRL_FAULT_RANGE : 0u);
}

/* Function f at the tiles: float32 in tiling order from 0.0f (as cmac_read), or
 * the exact int32 sum of the int16 weights times the scale. */
static float table_sum(const ctrl_tables_t *tab, int f, const uint32_t tiles[RLARM_CMAC_K])
{
    if (tab->format == CTRL_FMT_F32) {
        const float *w = tab->f32[f];
        float acc = 0.0f;
        for (int k = 0; k < RLARM_CMAC_K; k++)
            acc += w[tiles[k]];
        return acc;
    }
    const int16_t *w = tab->i16[f];
    int32_t acc = 0;
    for (int k = 0; k < RLARM_CMAC_K; k++)
        acc += (int32_t)w[tiles[k]];
    return (float)acc * tab->scale[f];
}

/* Saturate a torque; NaN sets *bad (the caller then outputs zero). */
static float saturate(float t, float tmax, uint32_t *bad)
{
    *bad |= (uint32_t)!(t == t);
    if (t > tmax)
        return tmax;
    if (t < -tmax)
        return -tmax;
    return t;
}

/* Zero torques, count the fault. */
static uint32_t fault(ctrl_instance_t *c, uint32_t flags, float tau[RLARM_JOINTS])
{
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = 0.0f;
    c->faults++;
    c->last_fault = flags;
    return flags;
}

uint32_t ctrl_step(ctrl_instance_t *c, const float x[RLARM_INPUTS], float tau[RLARM_JOINTS])
{
    uint32_t tiles[RLARM_CMAC_K], bad = 0;
    float t[RLARM_JOINTS];
    c->steps++;
    const uint32_t flags = check_input(c, x);
    if (flags)
        return fault(c, flags, tau);
    cmac_tiles(&c->layout, x, tiles);
    for (int j = 0; j < RLARM_JOINTS; j++)
        t[j] = saturate(table_sum(c->tab, RLARM_F_MU(j), tiles), c->lim.torque_max, &bad);
    if (bad)
        return fault(c, CTRL_FAULT_TABLE, tau);
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = t[j];
    c->last_fault = 0;
    return 0;
}

#if RLARM_CTRL_LEARN
int ctrl_learn_init(ctrl_instance_t *c, const learner_params_t *p, float *w, uint64_t seed)
{
    const ctrl_tables_t *tab = c->tab;
    if (!tables_ok(tab, 1))
        return CTRL_E_LEARN;
    for (uint32_t cell = 0; cell < tab->size; cell++)
        for (int f = 0; f < RLARM_FUNCS; f++)
            w[cell * (uint32_t)RLARM_FUNCS + (uint32_t)f] =
                tab->format == CTRL_FMT_F32 ? tab->f32[f][cell]
                                            : (float)tab->i16[f][cell] * tab->scale[f];
    if (learner_init(&c->learner, p, w, tab->size, 0) != LEARNER_OK)
        return CTRL_E_LEARN;
    prng_seed(&c->prng, seed, 54u);
    c->w = w;
    ctrl_reset(c);
    return CTRL_OK;
}

uint32_t ctrl_learn_step(ctrl_instance_t *c, const float x[RLARM_INPUTS], float r, int terminal,
                         float tau[RLARM_JOINTS])
{
    learner_t *l = &c->learner;
    uint32_t tiles[RLARM_CMAC_K], bad = 0;
    float out[RLARM_FUNCS], t[RLARM_JOINTS], e[2 * RLARM_JOINTS];
    c->steps++;
    const uint32_t flags = terminal ? 0u : check_input(c, x);
    if (flags) {
        /* A bad sensor ends the trial without learning from it. */
        c->have_prev = 0;
        learner_reset(l);
        return fault(c, flags, tau);
    }
    float v_next = 0.0f;
    if (!terminal) {
        cmac_tiles(&c->layout, x, tiles);
        cmac_read(c->w, tiles, out);
        v_next = out[RLARM_F_V];
    }
    if (c->have_prev)
        learner_update(l, c->prev_tiles, c->prev_e,
                       learner_td_error(l, r, c->prev_v, v_next, terminal));
    if (terminal) {
        c->have_prev = 0;
        learner_reset(l);
        for (int j = 0; j < RLARM_JOINTS; j++)
            tau[j] = 0.0f;
        c->last_fault = 0;
        return 0;
    }
    /* The action comes from the weights as just updated (on-line learning). */
    cmac_read(c->w, tiles, out);
    learner_act(out, &c->prng, t, e);
    for (int k = 0; k < RLARM_CMAC_K; k++)
        c->prev_tiles[k] = tiles[k];
    for (int i = 0; i < 2 * RLARM_JOINTS; i++)
        c->prev_e[i] = e[i];
    c->prev_v = out[RLARM_F_V];
    c->have_prev = 1;
    for (int j = 0; j < RLARM_JOINTS; j++)
        t[j] = saturate(t[j], c->lim.torque_max, &bad);
    if (bad) {
        c->have_prev = 0;
        learner_reset(l);
        return fault(c, CTRL_FAULT_TABLE, tau);
    }
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = t[j];
    c->last_fault = 0;
    return 0;
}
#endif
