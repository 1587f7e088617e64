/* ctrl.c - the freestanding control loop (see rlarm_ctrl.h for the exact step). */
#include "rlarm_ctrl.h"

#include <stddef.h>

/* Halfword SIMD of the Cortex-M4/M7 (ACLE intrinsics, a compiler header); other
 * targets compute the same lanes in plain C. */
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
#include <arm_acle.h>
#define CTRL_SIMD32 1
#else
#define CTRL_SIMD32 0
#endif

/* Lanes: K * e_i must stay below 2^15 and the element of tiling k is
 * (f + k) / K, taken as (f + k) with its low log2(K) bits cleared. */
RLARM_STATIC_ASSERT((RLARM_CMAC_K & (RLARM_CMAC_K - 1)) == 0, ctrl_needs_K_a_power_of_two);
#define LANE_LIMIT 32768u
#define LANE_ELEM ((0xFFFFu & ~(uint32_t)(RLARM_CMAC_K - 1)) * 0x10001u)

#if RLARM_CTRL_FIXED
/* Only the layout's constants of the generated header, not its tables. */
#define RLARM_TABLES_LAYOUT_ONLY 1
#include "rlarm_tables_gen.h"
#if RLARM_JOINTS != 2
#error "RLARM_CTRL_FIXED: the generated header describes a two-joint arm"
#endif
#define FIX_K ((uint32_t)RLARM_CMAC_K)
#define FIX_LANES(a, b) ((uint32_t)(a) | (uint32_t)(b) << 16)
#define FIX_DIRECT (!RLARM_TABLES_HASHED)
#define FIX_TOP(a, b) FIX_LANES(FIX_K * (RLARM_TABLES_Q##a - 1u), FIX_K * (RLARM_TABLES_Q##b - 1u))
/* the direct strides: stride_i = Q0 * ... * Q(i-1) */
#define FIX_S2 (RLARM_TABLES_Q0 * RLARM_TABLES_Q1)
#define FIX_S3 (FIX_S2 * RLARM_TABLES_Q2)
RLARM_STATIC_ASSERT(FIX_K * RLARM_TABLES_Q0 <= LANE_LIMIT && FIX_K * RLARM_TABLES_Q1 <= LANE_LIMIT &&
                        FIX_K * RLARM_TABLES_Q2 <= LANE_LIMIT && FIX_K * RLARM_TABLES_Q3 <= LANE_LIMIT,
                    fixed_layout_fits_lanes);
#if RLARM_GOAL_INPUTS > 0
#define FIX_S4 (FIX_S3 * RLARM_TABLES_Q3)
#define FIX_S5 (FIX_S4 * RLARM_TABLES_Q4)
RLARM_STATIC_ASSERT(FIX_K * RLARM_TABLES_Q4 <= LANE_LIMIT && FIX_K * RLARM_TABLES_Q5 <= LANE_LIMIT,
                    fixed_goal_layout_fits_lanes);
RLARM_STATIC_ASSERT(!FIX_DIRECT || FIX_S5 < LANE_LIMIT, fixed_strides_fit_lanes);
#define FIX_TOP_GOAL , FIX_TOP(4, 5)
#define FIX_STRIDE_GOAL , FIX_DIRECT * FIX_LANES(FIX_S4, FIX_S5)
#else
RLARM_STATIC_ASSERT(!FIX_DIRECT || FIX_S3 < LANE_LIMIT, fixed_strides_fit_lanes);
#define FIX_TOP_GOAL
#define FIX_STRIDE_GOAL
#endif
/* The step's layout at compile time: the compiler folds every field into the code. */
static const ctrl_fast_t ctrl_fixed = {
    .lo = RLARM_TABLES_LO,
    .scale = RLARM_TABLES_SCALE,
    .top2 = {FIX_TOP(0, 1), FIX_TOP(2, 3) FIX_TOP_GOAL},
    .stride2 = {FIX_DIRECT * FIX_LANES(1u, RLARM_TABLES_Q0), FIX_DIRECT * FIX_LANES(FIX_S2, FIX_S3)
                FIX_STRIDE_GOAL},
    .kcells = FIX_DIRECT * RLARM_TABLES_DIRECT_CELLS,
    .mask = RLARM_TABLES_HASHED * (RLARM_TABLES_SIZE - 1u),
    .hashed = RLARM_TABLES_HASHED,
    .format = RLARM_TABLES_FORMAT,
};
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
#if RLARM_GOAL_INPUTS > 0
    lim->dest_max = RLARM_CTRL_DEST_MAX;
#endif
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
#if RLARM_GOAL_INPUTS > 0
    crc = ctrl_crc32(crc, &tab->goal.enc, sizeof tab->goal.enc);
    crc = ctrl_crc32(crc, tab->goal.link, sizeof tab->goal.link);
#endif
    for (int f = 0; f < RLARM_FUNCS; f++) {
        if (tab->format == CTRL_FMT_F32 && tab->f32[f] != NULL) {
            crc = ctrl_crc32(crc, tab->f32[f], (size_t)tab->size * sizeof(float));
        } else if (tab->format == CTRL_FMT_I16 && tab->i16[f] != NULL) {
            crc = ctrl_crc32(crc, &tab->scale[f], sizeof(float));
            crc = ctrl_crc32(crc, tab->i16[f], (size_t)tab->size * sizeof(int16_t));
        } else if (tab->format == CTRL_FMT_I8 && tab->i8[f] != NULL) {
            crc = ctrl_crc32(crc, &tab->scale[f], sizeof(float));
            crc = ctrl_crc32(crc, tab->i8[f], (size_t)tab->size * sizeof(int8_t));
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
        } else if (tab->format == CTRL_FMT_I16 || tab->format == CTRL_FMT_I8) {
            const void *a = tab->format == CTRL_FMT_I16 ? (const void *)tab->i16[f] : (const void *)tab->i8[f];
            if (a == NULL || !finite_f(tab->scale[f]) || !(tab->scale[f] > 0.0f))
                return 0;
        } else {
            return 0;
        }
    }
    return 1;
}

/* The step's packed layout of L; 0 when some input needs more than the lanes hold. */
static int fast_init(ctrl_fast_t *P, const cmac_layout_t *L, uint32_t format)
{
    const uint32_t K = (uint32_t)RLARM_CMAC_K;
    for (int i = 0; i < RLARM_INPUTS; i++) {
        if (L->q[i] > LANE_LIMIT / K || (!L->hashed && L->stride[i] >= LANE_LIMIT))
            return 0;
        P->lo[i] = L->lo[i];
        P->scale[i] = L->scale[i];
    }
    for (int p = 0; p < RLARM_INPUTS / 2; p++) {
        P->top2[p] = K * (L->q[2 * p] - 1u) | K * (L->q[2 * p + 1] - 1u) << 16;
        P->stride2[p] = L->hashed ? 0u : L->stride[2 * p] | L->stride[2 * p + 1] << 16;
    }
    P->kcells = L->hashed ? 0u : K * L->cells;
    P->mask = L->hashed ? L->size - 1u : 0u;
    P->hashed = L->hashed;
    P->format = format;
    return 1;
}

#if RLARM_CTRL_FIXED
/* 1 when P is the compiled-in layout, every float bit for bit. */
static int fast_is_fixed(const ctrl_fast_t *P)
{
    const ctrl_fast_t *F = &ctrl_fixed;
    uint32_t diff = (P->kcells ^ F->kcells) | (P->mask ^ F->mask) | (P->hashed ^ F->hashed) |
                    (P->format ^ F->format);
    for (int i = 0; i < RLARM_INPUTS; i++)
        diff |= (rlarm_f2u(P->lo[i]) ^ rlarm_f2u(F->lo[i])) | (rlarm_f2u(P->scale[i]) ^ rlarm_f2u(F->scale[i]));
    for (int p = 0; p < RLARM_INPUTS / 2; p++)
        diff |= (P->top2[p] ^ F->top2[p]) | (P->stride2[p] ^ F->stride2[p]);
    return diff == 0;
}
#endif

int ctrl_init(ctrl_instance_t *c, const ctrl_tables_t *tab, const ctrl_limits_t *lim)
{
    if (cmac_layout_init(&c->layout, tab->lo, tab->width, tab->q, tab->size) != CMAC_OK)
        return CTRL_E_LAYOUT;
    if (c->layout.hashed != tab->hashed)
        return CTRL_E_HASHED;
    if (!tables_ok(tab, 0))
        return CTRL_E_FORMAT;
    if (!fast_init(&c->fast, &c->layout, tab->format))
        return CTRL_E_LAYOUT;
#if RLARM_CTRL_FIXED
    if (!fast_is_fixed(&c->fast))
        return CTRL_E_BUILD;
#endif
    if (ctrl_tables_crc32(tab) != tab->crc32)
        return CTRL_E_CRC;
#if RLARM_GOAL_INPUTS > 0
    if (goal_geom_check(&tab->goal) != GOAL_OK)
        return CTRL_E_GOAL;
    if (!finite_f(lim->dest_max) || !(lim->dest_max > 0.0f) || !finite_f(2.0f * lim->dest_max))
        return CTRL_E_LIMITS;
#endif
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
    c->path = tab->format | (c->layout.hashed ? 4u : 0u);
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const int f = RLARM_F_MU(j);
        c->mu[j] = tab->format == CTRL_FMT_I16  ? (const void *)tab->i16[f]
                   : tab->format == CTRL_FMT_I8 ? (const void *)tab->i8[f]
                                                : (const void *)tab->f32[f];
        c->mu_scale[j] = tab->format == CTRL_FMT_F32 ? 1.0f : tab->scale[f];
        c->in_lo[2 * j] = lim->th_min[j];
        c->in_hi[2 * j] = lim->th_max[j];
        c->in_lo[2 * j + 1] = -lim->rate_max;
        c->in_hi[2 * j + 1] = lim->rate_max;
    }
#if RLARM_GOAL_INPUTS > 0
    {
        /* every value a goal input can take: |D_i| <= dest_max and, for the error,
         * |tip_i| <= the reach (|sin|, |cos| <= 1 + 2^-23; a margin of 2^-10
         * covers them and the sum's roundings) */
        float reach = 0.0f;
        for (int k = 0; k < RLARM_JOINTS; k++)
            reach += tab->goal.link[k];
        const float g = lim->dest_max + (tab->goal.enc == GOAL_ENC_ERROR ? reach * (1.0f + 0x1p-10f) : 0.0f);
        if (!finite_f(g))
            return CTRL_E_LIMITS;
        for (int i = RLARM_STATE; i < RLARM_INPUTS; i++) {
            c->in_lo[i] = -g;
            c->in_hi[i] = g;
        }
        c->goal = tab->goal;
    }
#endif
    c->tmax2 = rlarm_f2u(lim->torque_max) << 1;
    for (int i = 0; i < RLARM_INPUTS; i++) {
        /* (x - lo) * scale is monotonic in x: its ends bound every accepted input's,
         * and the lanes hold fine cells of magnitude below 2^15. */
        const float u0 = (c->in_lo[i] - c->layout.lo[i]) * c->layout.scale[i];
        const float u1 = (c->in_hi[i] - c->layout.lo[i]) * c->layout.scale[i];
        if (!(u0 > -32768.0f && u1 < 32768.0f))
            return CTRL_E_LIMITS;
    }
    for (int i = 0; i < RLARM_STATE; i++) {
        c->in_mid[i] = 0.5f * (c->in_lo[i] + c->in_hi[i]);
        c->in_half2[i] = rlarm_f2u(0.5f * (c->in_hi[i] - c->in_lo[i])) << 1;
    }
#if RLARM_CTRL_LEARN
    c->learning = 0u;
#endif
    c->super_on = RLARM_CTRL_SUPER;
#if RLARM_GOAL_INPUTS > 0
    c->dest[0] = c->dest[1] = 0.0f;
    c->have_dest = 0u;
#endif
    ctrl_reset(c);
    return CTRL_OK;
}

#if RLARM_GOAL_INPUTS > 0
int ctrl_set_dest(ctrl_instance_t *c, const float dest[2])
{
    for (int i = 0; i < 2; i++)
        if (!(dest[i] >= -c->lim.dest_max && dest[i] <= c->lim.dest_max)) /* NaN fails too */
            return CTRL_E_DEST;
    c->dest[0] = dest[0];
    c->dest[1] = dest[1];
    c->have_dest = 1u;
    return CTRL_OK;
}

/* The CMAC input of joint readings x: x, then the goal inputs (rlarm_goal.h). */
static inline void goal_x(const ctrl_instance_t *c, const float x[RLARM_STATE], float xin[RLARM_INPUTS])
{
    for (int i = 0; i < RLARM_STATE; i++)
        xin[i] = x[i];
    goal_inputs(&c->goal, c->dest, xin);
}
#endif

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

/* The flags of an input that failed the fast test: the two told apart. */
static uint32_t input_fault(const float x[RLARM_STATE])
{
    uint32_t nonfinite = 0;
    for (int i = 0; i < RLARM_STATE; i++)
        nonfinite |= (uint32_t)!finite_f(x[i]);
    return nonfinite ? CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE : CTRL_FAULT_RANGE;
}

/* The fault flags of input x. Fast path: for each input, the bits of x - centre
 * shifted left by one (the sign dropped) compared as an unsigned integer with the
 * half-width's, shifted the same: for non-negative floats the bit order is the
 * numeric order, and NaN and infinity lie above every finite half-width, so one
 * integer compare accepts exactly the finite x with |x - centre| <= half-width
 * (float arithmetic). A good input passes every compare: the fast path is the same
 * instructions for every accepted x. */
static inline uint32_t check_input(const ctrl_instance_t *c, const float x[RLARM_STATE])
{
    int ok = 1;
    RLARM_UNROLL
    for (int i = 0; i < RLARM_STATE; i++)
        ok = ok && (rlarm_f2u(x[i] - c->in_mid[i]) << 1) <= c->in_half2[i];
    return ok ? 0u : input_fault(x);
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

/* Two signed lanes (each of magnitude below 2^15), each clamped to [0, its top]. */
static inline uint32_t clamp_lanes(uint32_t h, uint32_t top)
{
#if CTRL_SIMD32
    /* the builtin behind ACLE's __usat16, whose macro trips -Wsign-conversion */
    h = (uint32_t)__builtin_arm_usat16((int32_t)h, 15);
    return h - __uqsub16(h, top); /* min(h, top) per lane: h - max(h - top, 0) */
#else
    uint32_t out = 0;
    for (int s = 0; s < 32; s += 16) {
        const uint32_t u = (h >> s) & 0xFFFFu, t = (top >> s) & 0xFFFFu;
        const uint32_t v = u >= 0x8000u ? 0u : u; /* a negative lane: 0 */
        out |= (v > t ? t : v) << s;
    }
    return out;
#endif
}

/* The sum of the two lane products of a and b (lanes below 2^15); plus acc. */
static inline uint32_t dot_lanes(uint32_t a, uint32_t b)
{
#if CTRL_SIMD32
    return (uint32_t)__smuad((int16x2_t)a, (int16x2_t)b);
#else
    return (a & 0xFFFFu) * (b & 0xFFFFu) + (a >> 16) * (b >> 16);
#endif
}
static inline uint32_t dot_lanes_acc(uint32_t a, uint32_t b, uint32_t acc)
{
#if CTRL_SIMD32
    return (uint32_t)__smlad((int16x2_t)a, (int16x2_t)b, (int32_t)acc);
#else
    return acc + dot_lanes(a, b);
#endif
}

/* The K tiles of x (see rlarm_ctrl.h, step 2), as cell * unit (unit: the bytes of
 * a weight, or 1), for a constant `hashed`. The fine cells of inputs 2p and 2p+1
 * go side by side in one word, clamped to K * (q - 1), the first fine cell of the
 * last element: every tiling k then takes the element (f + k) / K <= q - 1 with no
 * further clamp, the same elements as cmac_tiles' min((f + k) / K, q - 1) on its f
 * clamped to K * q - 1. Direct: K times the cell, as k * K * cells plus the dot
 * product of the lanes K * element with the lanes of the strides. */
static RLARM_ALWAYS_INLINE void tiles_fast(const ctrl_fast_t *P, const float x[RLARM_INPUTS],
                                           uint32_t tiles[RLARM_CMAC_K], int hashed,
                                           uint32_t unit)
{
    const uint32_t K = (uint32_t)RLARM_CMAC_K;
    uint32_t h[RLARM_INPUTS / 2];
    RLARM_UNROLL
    for (int p = 0; p < RLARM_INPUTS / 2; p++) {
        const int32_t v0 = (int32_t)((x[2 * p] - P->lo[2 * p]) * P->scale[2 * p]);
        const int32_t v1 = (int32_t)((x[2 * p + 1] - P->lo[2 * p + 1]) * P->scale[2 * p + 1]);
        h[p] = clamp_lanes(((uint32_t)v0 & 0xFFFFu) | (uint32_t)v1 << 16, P->top2[p]);
    }
    RLARM_UNROLL
    for (uint32_t k = 0; k < K; k++) {
        if (!hashed) {
            const uint32_t e0 = (h[0] + k * 0x10001u) & LANE_ELEM;
            uint32_t acc = k ? dot_lanes_acc(e0, P->stride2[0], k * P->kcells) : dot_lanes(e0, P->stride2[0]);
            RLARM_UNROLL
            for (int p = 1; p < RLARM_INPUTS / 2; p++)
                acc = dot_lanes_acc((h[p] + k * 0x10001u) & LANE_ELEM, P->stride2[p], acc);
            /* acc = K * cell exactly: scale it to cell * unit */
            tiles[k] = unit >= K ? acc * (unit / K) : acc / (K / unit);
        } else {
            uint32_t e[RLARM_INPUTS];
            RLARM_UNROLL
            for (int p = 0; p < RLARM_INPUTS / 2; p++) {
                const uint32_t t = h[p] + k * 0x10001u;
                e[2 * p] = (t & 0xFFFFu) / K;
                e[2 * p + 1] = (t >> 16) / K;
            }
            tiles[k] = (cmac_hash(k, e) & P->mask) * unit;
        }
    }
}

void ctrl_tiles(const ctrl_instance_t *c, const float x[RLARM_INPUTS], uint32_t tiles[RLARM_CMAC_K])
{
    if (c->fast.hashed)
        tiles_fast(&c->fast, x, tiles, 1, 1u);
    else
        tiles_fast(&c->fast, x, tiles, 0, 1u);
}

/* A step whose sum (bits b) is beyond +/- torque_max or not finite: saturate, or
 * fault when a sum is not finite (a corrupted table). */
static uint32_t out_of_range(ctrl_instance_t *c, const uint32_t b[RLARM_JOINTS], float tau[RLARM_JOINTS])
{
    uint32_t bad = 0;
    for (int j = 0; j < RLARM_JOINTS; j++)
        bad |= (uint32_t)((b[j] << 1) >= 0xFF000000u); /* exponent all ones: inf or NaN */
    if (bad)
        return fault(c, CTRL_FAULT_TABLE, tau);
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = saturate(rlarm_u2f(b[j]), c->lim.torque_max);
    if (RLARM_CTRL_SUPER && c->super_on)
        super_output(&c->super, tau); /* the supervisor's record of the output */
    c->last_fault = 0;
    return 0;
}

/* 1 when some sum (bits b) is beyond +/- torque_max, infinite or NaN: one
 * integer compare each, the sign shifted out. */
static inline int sat_or_bad(const ctrl_instance_t *c, const uint32_t b[RLARM_JOINTS])
{
    for (int j = 0; j < RLARM_JOINTS; j++)
        if ((b[j] << 1) > c->tmax2)
            return 1;
    return 0;
}

/* The greedy step for a constant format fmt (CTRL_FMT_*), hashed and layout P: the
 * compiler makes one straight-line body per fast path, with no run-time test of the
 * format. */
static RLARM_ALWAYS_INLINE uint32_t step_path(ctrl_instance_t *c, const ctrl_fast_t *P,
                                              const float x[RLARM_STATE],
                                              float tau[RLARM_JOINTS], uint32_t fmt, int hashed)
{
    uint32_t off[RLARM_CMAC_K], b[RLARM_JOINTS];
    c->steps++;
#if RLARM_GOAL_INPUTS > 0
    const uint32_t nodest = c->have_dest ? 0u : CTRL_FAULT_NODEST;
#else
    const uint32_t nodest = 0u;
#endif
    const uint32_t flags = check_input(c, x);
    if (RLARM_CTRL_SUPER && c->super_on && super_check(&c->super, x, flags)) /* supervisor */
        return fault(c, flags | nodest | CTRL_FAULT_SENSOR, tau);
    if (flags | nodest)
        return fault(c, flags | nodest, tau);
    const uint32_t unit = fmt == CTRL_FMT_I16  ? (uint32_t)sizeof(int16_t)
                          : fmt == CTRL_FMT_I8 ? (uint32_t)sizeof(int8_t)
                                               : (uint32_t)sizeof(float);
#if RLARM_GOAL_INPUTS > 0
    float xin[RLARM_INPUTS];
    goal_x(c, x, xin); /* finite, inside the box ctrl_init checked: the lanes hold it */
    tiles_fast(P, xin, off, hashed, unit);
#else
    tiles_fast(P, x, off, hashed, unit);
#endif
    RLARM_UNROLL
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const char *w = (const char *)c->mu[j];
        float acc;
        if (fmt != CTRL_FMT_F32) {
            /* the exact int32 sum, one rounding, one product */
            int32_t sum = 0;
            RLARM_UNROLL
            for (int k = 0; k < RLARM_CMAC_K; k++)
                sum += fmt == CTRL_FMT_I16 ? (int32_t)*(const int16_t *)(const void *)(w + off[k])
                                           : (int32_t)*(const int8_t *)(const void *)(w + off[k]);
            acc = (float)sum * c->mu_scale[j];
        } else {
            /* cmac_read's order; from the first weight, not from 0.0f + it, which
             * differs only in a sum of negative zeros (-0 here, +0 there) */
            acc = *(const float *)(const void *)(w + off[0]);
            RLARM_UNROLL
            for (int k = 1; k < RLARM_CMAC_K; k++)
                acc += *(const float *)(const void *)(w + off[k]);
        }
        b[j] = rlarm_f2u(acc);
    }
    if (sat_or_bad(c, b))
        return out_of_range(c, b, tau);
    RLARM_UNROLL
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = rlarm_u2f(b[j]);
    if (RLARM_CTRL_SUPER && c->super_on)
        super_output(&c->super, tau); /* the supervisor's record of the output */
    c->last_fault = 0;
    return 0;
}

uint32_t ctrl_step(ctrl_instance_t *c, const float x[RLARM_STATE], float tau[RLARM_JOINTS])
{
#if RLARM_CTRL_FIXED
    /* only the exported format's path, its layout folded in */
    return step_path(c, &ctrl_fixed, x, tau, RLARM_TABLES_FORMAT, RLARM_TABLES_HASHED);
#else
    switch (c->path) {
    case CTRL_FMT_F32:
        return step_path(c, &c->fast, x, tau, CTRL_FMT_F32, 0);
    case CTRL_FMT_I16:
        return step_path(c, &c->fast, x, tau, CTRL_FMT_I16, 0);
    case CTRL_FMT_I8:
        return step_path(c, &c->fast, x, tau, CTRL_FMT_I8, 0);
    case 4u | CTRL_FMT_F32:
        return step_path(c, &c->fast, x, tau, CTRL_FMT_F32, 1);
    case 4u | CTRL_FMT_I16:
        return step_path(c, &c->fast, x, tau, CTRL_FMT_I16, 1);
    default:
        return step_path(c, &c->fast, x, tau, CTRL_FMT_I8, 1);
    }
#endif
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
                tab->format == CTRL_FMT_F32   ? tab->f32[f][cell]
                : tab->format == CTRL_FMT_I16 ? (float)tab->i16[f][cell] * tab->scale[f]
                                              : (float)tab->i8[f][cell] * tab->scale[f];
    if (agent_init(&c->agent, &c->layout, p, w, 0, seed) != AGENT_OK)
        return CTRL_E_LEARN;
    c->learning = 1u;
    ctrl_reset(c);
    return CTRL_OK;
}

uint32_t ctrl_learn_step(ctrl_instance_t *c, const float x[RLARM_STATE], float r, int end,
                         float tau[RLARM_JOINTS])
{
    float t[RLARM_JOINTS];
    uint32_t bad = 0;
    c->steps++;
    if (end != AGENT_GO && end != AGENT_TIMEOUT)
        end = AGENT_TERMINAL;
    uint32_t flags = end == AGENT_TERMINAL ? 0u : check_input(c, x);
#if RLARM_GOAL_INPUTS > 0
    flags |= c->have_dest ? 0u : CTRL_FAULT_NODEST;
#endif
    if (flags) {
        agent_reset(&c->agent);
        return fault(c, flags, tau);
    }
#if RLARM_GOAL_INPUTS > 0
    /* the goal inputs of the current destination; a terminal reading is not checked,
     * and the agent does not read its input then */
    float xin[RLARM_INPUTS];
    goal_x(c, x, xin);
    agent_step(&c->agent, xin, r, end, t);
#else
    agent_step(&c->agent, x, r, end, t);
#endif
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
