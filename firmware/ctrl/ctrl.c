/* ctrl.c - the freestanding control loop (see rlarm_ctrl.h for the exact step). */
#include "rlarm_ctrl.h"

#include <stddef.h>

/* Unroll the fixed loops of the step (K, inputs, joints: compile-time counts), so
 * the fast path is straight-line code on the MCU; GCC-only, a no-op elsewhere. */
#if defined(__GNUC__) && !defined(__clang__)
#define CTRL_UNROLL _Pragma("GCC unroll 64")
#else
#define CTRL_UNROLL
#endif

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

uint32_t ctrl_crc32(uint32_t crc, const void *data, size_t n)
{
    /* Four bits at a time: a 64-byte table instead of zlib's 1 KB, two lookups
     * per byte; the check runs once, at boot. */
    static const uint32_t nib[16] = {
        0x00000000u, 0x1db71064u, 0x3b6e20c8u, 0x26d930acu, 0x76dc4190u, 0x6b6b51f4u,
        0x4db26158u, 0x5005713cu, 0xedb88320u, 0xf00f9344u, 0xd6d6a3e8u, 0xcb61b38cu,
        0x9b64c2b0u, 0x86d3d2d4u, 0xa00ae278u, 0xbdbdf21cu};
    const unsigned char *p = data;
    crc = ~crc;
    for (size_t i = 0; i < n; i++) {
        crc ^= p[i];
        crc = nib[crc & 0xFu] ^ (crc >> 4);
        crc = nib[crc & 0xFu] ^ (crc >> 4);
    }
    return ~crc;
}

uint32_t ctrl_tables_crc32(const ctrl_tables_t *tab)
{
    uint32_t crc = 0;
    for (int f = 0; f < RLARM_FUNCS; f++) {
        if (tab->format == CTRL_FMT_F32 && tab->f32[f] != NULL) {
            crc = ctrl_crc32(crc, tab->f32[f], (size_t)tab->size * sizeof(float));
        } else if (tab->format == CTRL_FMT_I16 && tab->i16[f] != NULL) {
            crc = ctrl_crc32(crc, &tab->scale[f], sizeof(float));
            crc = ctrl_crc32(crc, tab->i16[f], (size_t)tab->size * sizeof(int16_t));
        }
    }
    return crc;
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
    if (ctrl_tables_crc32(tab) != tab->crc32)
        return CTRL_E_CRC;
    for (int j = 0; j < RLARM_JOINTS; j++)
        if (!finite_f(lim->th_min[j]) || !finite_f(lim->th_max[j]) ||
            !(lim->th_min[j] <= lim->th_max[j]) || !finite_f(lim->th_max[j] - lim->th_min[j]))
            return CTRL_E_LIMITS;
    /* the widths too: an infinite half-width would accept every finite input */
    if (!finite_f(lim->rate_max) || !(lim->rate_max > 0.0f) || !finite_f(2.0f * lim->rate_max) ||
        !finite_f(lim->torque_max) || !(lim->torque_max > 0.0f))
        return CTRL_E_LIMITS;
    c->tab = tab;
    c->lim = *lim;
    c->path = (tab->format == CTRL_FMT_I16 ? 1u : 0u) | (c->layout.hashed ? 2u : 0u);
    for (int j = 0; j < RLARM_JOINTS; j++) {
        c->in_lo[2 * j] = lim->th_min[j];
        c->in_hi[2 * j] = lim->th_max[j];
        c->in_lo[2 * j + 1] = -lim->rate_max;
        c->in_hi[2 * j + 1] = lim->rate_max;
    }
    for (int i = 0; i < RLARM_INPUTS; i++) {
        /* (x - lo) * scale is monotonic in x: its ends bound every accepted input's. */
        const float u0 = (c->in_lo[i] - c->layout.lo[i]) * c->layout.scale[i];
        const float u1 = (c->in_hi[i] - c->layout.lo[i]) * c->layout.scale[i];
        if (!(u0 >= -1073741824.0f && u1 <= 1073741824.0f))
            return CTRL_E_LIMITS;
        union {
            float f;
            uint32_t u;
        } h;
        c->in_mid[i] = 0.5f * (c->in_lo[i] + c->in_hi[i]);
        h.f = 0.5f * (c->in_hi[i] - c->in_lo[i]);
        c->in_half_bits[i] = h.u;
        c->top[i] = (int32_t)((c->layout.q[i] - 1u) * (uint32_t)RLARM_CMAC_K);
        c->qm[i] = c->layout.q[i] - 1u;
    }
#if RLARM_CTRL_LEARN
    c->learning = 0u;
#endif
    c->super_on = RLARM_CTRL_SUPER;
    ctrl_reset(c);
    return CTRL_OK;
}

void ctrl_reset(ctrl_instance_t *c)
{
    c->steps = 0;
    c->faults = 0;
    c->last_fault = 0;
    super_reset(&c->super);
#if RLARM_CTRL_LEARN
    if (c->learning)
        agent_reset(&c->agent);
#endif
}

/* The fault flags of input x. Fast path: for each input, the bits of
 * |x - centre| (sign cleared) compared as an unsigned integer with the bits of
 * the half-width: for non-negative floats the bit order is the numeric order,
 * and NaN and infinity lie above every finite half-width, so one integer compare
 * accepts exactly the finite x with |x - centre| <= half-width (float arithmetic).
 * The two flags are told apart only on the fault path. */
static inline uint32_t check_input(const ctrl_instance_t *c, const float x[RLARM_INPUTS])
{
    uint32_t out = 0;
    CTRL_UNROLL
    for (int i = 0; i < RLARM_INPUTS; i++) {
        union {
            float f;
            uint32_t u;
        } d;
        d.f = x[i] - c->in_mid[i];
        out |= (uint32_t)((d.u & 0x7FFFFFFFu) > c->in_half_bits[i]);
    }
    if (!out)
        return 0;
    uint32_t nonfinite = 0;
    for (int i = 0; i < RLARM_INPUTS; i++)
        nonfinite |= (uint32_t)!finite_f(x[i]);
    return nonfinite ? CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE : CTRL_FAULT_RANGE;
}

/* Saturate a torque to [-tmax, tmax]; NaN passes through (the callers test it). */
static inline float saturate(float t, float tmax)
{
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

/* The K tiles of x (see rlarm_ctrl.h, step 2), for a constant `hashed`. The fine
 * cell is clamped to K * (q - 1), the first fine cell of the last element: every
 * tiling then gives (f + k) / K <= q - 1 with no further clamp, the same elements
 * as cmac_tiles' min((f + k) / K, q - 1) on its f clamped to K * q - 1. */
static inline __attribute__((always_inline)) void tiles_fast(const ctrl_instance_t *c,
                                                             const float x[RLARM_INPUTS],
                                                             uint32_t tiles[RLARM_CMAC_K],
                                                             int hashed)
{
    const cmac_layout_t *L = &c->layout;
    const uint32_t K = (uint32_t)RLARM_CMAC_K;
    uint32_t f[RLARM_INPUTS];
    CTRL_UNROLL
    for (int i = 0; i < RLARM_INPUTS; i++) {
        int32_t v = (int32_t)((x[i] - L->lo[i]) * L->scale[i]);
        v = v < 0 ? 0 : v;
        f[i] = (uint32_t)(v > c->top[i] ? c->top[i] : v);
    }
    CTRL_UNROLL
    for (uint32_t k = 0; k < K; k++) {
        if (!hashed) {
            uint32_t cell = k * L->cells;
            CTRL_UNROLL
            for (int i = 0; i < RLARM_INPUTS; i++)
                cell += (f[i] + k) / K * L->stride[i];
            tiles[k] = cell;
        } else {
            uint32_t e[RLARM_INPUTS];
            CTRL_UNROLL
            for (int i = 0; i < RLARM_INPUTS; i++)
                e[i] = (f[i] + k) / K;
            tiles[k] = cmac_hash(k, e) & (L->size - 1u);
        }
    }
}

void ctrl_tiles(const ctrl_instance_t *c, const float x[RLARM_INPUTS], uint32_t tiles[RLARM_CMAC_K])
{
    if (c->layout.hashed)
        tiles_fast(c, x, tiles, 1);
    else
        tiles_fast(c, x, tiles, 0);
}

/* The greedy step for constant (i16, hashed): the compiler makes one
 * straight-line body per fast path, with no run-time test of the format. */
static inline __attribute__((always_inline)) uint32_t step_path(ctrl_instance_t *c,
                                                                const float x[RLARM_INPUTS],
                                                                float tau[RLARM_JOINTS],
                                                                int i16, int hashed)
{
    const ctrl_tables_t *tab = c->tab;
    uint32_t tiles[RLARM_CMAC_K];
    float t[RLARM_JOINTS];
    c->steps++;
    const uint32_t flags = check_input(c, x);
    if (RLARM_CTRL_SUPER && c->super_on && super_check(&c->super, x, flags)) /* supervisor */
        return fault(c, flags | CTRL_FAULT_SENSOR, tau);
    if (flags)
        return fault(c, flags, tau);
    tiles_fast(c, x, tiles, hashed);
    const float tmax = c->lim.torque_max;
    uint32_t bad = 0;
    CTRL_UNROLL
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const int f = RLARM_F_MU(j);
        float acc;
        if (i16) {
            /* the exact int32 sum, one rounding, one product: never NaN (finite scale) */
            const int16_t *w = tab->i16[f];
            int32_t sum = 0;
            CTRL_UNROLL
            for (int k = 0; k < RLARM_CMAC_K; k++)
                sum += (int32_t)w[tiles[k]];
            acc = (float)sum * tab->scale[f];
            bad |= (uint32_t)!finite_f(acc); /* a huge scale overflows: a bad table */
        } else {
            /* cmac_read's order and start value: bit-equal to the host */
            const float *w = tab->f32[f];
            acc = 0.0f;
            CTRL_UNROLL
            for (int k = 0; k < RLARM_CMAC_K; k++)
                acc += w[tiles[k]];
            bad |= (uint32_t)!finite_f(acc); /* NaN or an overflowing sum: a bad table */
        }
        t[j] = saturate(acc, tmax);
    }
    if (bad)
        return fault(c, CTRL_FAULT_TABLE, tau);
    CTRL_UNROLL
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = t[j];
    if (RLARM_CTRL_SUPER && c->super_on)
        super_output(&c->super, tau); /* the supervisor's record of the output */
    c->last_fault = 0;
    return 0;
}

uint32_t ctrl_step(ctrl_instance_t *c, const float x[RLARM_INPUTS], float tau[RLARM_JOINTS])
{
    switch (c->path) {
    case 0u:
        return step_path(c, x, tau, 0, 0);
    case 1u:
        return step_path(c, x, tau, 1, 0);
    case 2u:
        return step_path(c, x, tau, 0, 1);
    default:
        return step_path(c, x, tau, 1, 1);
    }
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
    if (agent_init(&c->agent, &c->layout, p, w, 0, seed) != AGENT_OK)
        return CTRL_E_LEARN;
    c->learning = 1u;
    ctrl_reset(c);
    return CTRL_OK;
}

uint32_t ctrl_learn_step(ctrl_instance_t *c, const float x[RLARM_INPUTS], float r, int end,
                         float tau[RLARM_JOINTS])
{
    float t[RLARM_JOINTS];
    uint32_t bad = 0;
    c->steps++;
    if (end != AGENT_GO && end != AGENT_TIMEOUT)
        end = AGENT_TERMINAL;
    const uint32_t flags = end == AGENT_TERMINAL ? 0u : check_input(c, x);
    if (flags) {
        agent_reset(&c->agent);
        return fault(c, flags, tau);
    }
    agent_step(&c->agent, x, r, end, t);
    if (end != AGENT_GO) {
        for (int j = 0; j < RLARM_JOINTS; j++)
            tau[j] = 0.0f;
        c->last_fault = 0;
        return 0;
    }
    for (int j = 0; j < RLARM_JOINTS; j++) {
        bad |= (uint32_t)!finite_f(t[j]);
        t[j] = saturate(t[j], c->lim.torque_max);
    }
    if (bad) {
        agent_reset(&c->agent);
        return fault(c, CTRL_FAULT_TABLE, tau);
    }
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = t[j];
    c->last_fault = 0;
    return 0;
}
#endif
