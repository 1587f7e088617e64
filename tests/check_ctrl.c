/* check_ctrl.c - the freestanding controller: tiles, float, int16 and int8 sums, safe
 * output on bad sensors, saturation, init checks. */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rlarm_cmac.h"
#include "rlarm_ctrl.h"
#include "rlarm_prng.h"
#include "io/ctab.h"
#include "learn/train.h"

static scenario_t scn;
static preset_t direct, hashed;
static float w[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static ctab_t tab_f, tab_i, tab_8;
static ctrl_limits_t lim;
static prng_t g;

/* Weights in [-a, a]; their mu columns as float32, int16 and int8 descriptors. */
static void fill(const cmac_layout_t *L, float a)
{
    for (uint32_t i = 0; i < L->size * RLARM_FUNCS; i++)
        w[i] = a * (2.0f * prng_uniform(&g) - 1.0f);
    ctab_build(&tab_f, L, w, 0.02f, CTRL_FMT_F32, CTAB_MU);
    ctab_build(&tab_i, L, w, 0.02f, CTRL_FMT_I16, CTAB_MU);
    ctab_build(&tab_8, L, w, 0.02f, CTRL_FMT_I8, CTAB_MU);
}

static void setup(void)
{
    scn_default(&scn);
    ck_assert_int_eq(preset_get("case2", &scn, 0, &direct), 0);
    ck_assert_int_eq(preset_get("case2", &scn, 4096, &hashed), 0);
    ctrl_limits_default(&lim);
    prng_seed(&g, 7u, 3u);
}

/* A random state inside the accepted box (a few exactly on its edges). */
static void random_state(const ctrl_instance_t *c, int n, float x[RLARM_INPUTS])
{
    for (int i = 0; i < RLARM_INPUTS; i++) {
        const float u = prng_uniform(&g);
        x[i] = c->in_lo[i] + (c->in_hi[i] - c->in_lo[i]) * u;
        if (n % 17 == 0)
            x[i] = (n / 17) % 2 ? c->in_hi[i] : c->in_lo[i];
    }
}

/* ctrl_tiles equals cmac_tiles, and the float step equals cmac_read's mu bit for
 * bit, on direct and hashed layouts. */
START_TEST(float_equals_cmac_read)
{
    const cmac_layout_t *L = _i ? &hashed.layout : &direct.layout;
    ctrl_instance_t c;
    fill(L, 5.0f);
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &lim), CTRL_OK);
    c.super_on = 0u; /* independent readings, not a trajectory */
    for (int n = 0; n < 20000; n++) {
        float x[RLARM_INPUTS], tau[2], out[RLARM_FUNCS];
        uint32_t t1[RLARM_CMAC_K], t2[RLARM_CMAC_K];
        random_state(&c, n, x);
        cmac_tiles(L, x, t1);
        ctrl_tiles(&c, x, t2);
        ck_assert_mem_eq(t1, t2, sizeof t1);
        cmac_read(w, t1, out);
        ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
        for (int j = 0; j < 2; j++) {
            const float want = fmaxf(-lim.torque_max, fminf(lim.torque_max, out[RLARM_F_MU(j)]));
            uint32_t a, b;
            memcpy(&a, &want, 4);
            memcpy(&b, &tau[j], 4);
            if (want != 0.0f) /* +0 and -0 both fine only for a zero sum */
                ck_assert_uint_eq(a, b);
            else
                ck_assert(tau[j] == 0.0f);
        }
    }
}
END_TEST

/* int16 (_i 0, 1: direct, hashed) and int8 (_i 2, 3): |mu_q - mu_f32| <= K * scale / 2
 * (plus float rounding of the sums); the step's mu is the integers' int32 sum times
 * the scale, bit for bit. */
START_TEST(int_within_half_step)
{
    const cmac_layout_t *L = _i & 1 ? &hashed.layout : &direct.layout;
    const ctab_t *tq = _i & 2 ? &tab_8 : &tab_i;
    const int32_t qmax = _i & 2 ? 127 : 32767;
    ctrl_instance_t cf, ci;
    fill(L, 4.0f);
    ck_assert_int_eq(ctrl_init(&cf, &tab_f.tab, &lim), CTRL_OK);
    cf.super_on = 0u; /* independent readings, not a trajectory */
    ck_assert_int_eq(ctrl_init(&ci, &tq->tab, &lim), CTRL_OK);
    ci.super_on = 0u; /* independent readings, not a trajectory */
    for (int j = 0; j < 2; j++) {
        /* every stored weight within half a step of its float; the largest one at +/- M */
        const int f = RLARM_F_MU(j);
        const float s = tq->tab.scale[f];
        int32_t big = 0;
        for (uint32_t c = 0; c < L->size; c++) {
            const int32_t q = _i & 2 ? tq->i8[f][c] : tq->i16[f][c];
            big = abs(q) > big ? abs(q) : big;
            ck_assert_double_le(fabs((double)q * s - (double)tab_f.f32[f][c]), 0.5 * s * (1.0 + 1e-3));
        }
        ck_assert_int_eq(big, qmax);
    }
    for (int n = 0; n < 20000; n++) {
        float x[RLARM_INPUTS], a[2], b[2];
        uint32_t tiles[RLARM_CMAC_K];
        random_state(&cf, n, x);
        ck_assert_uint_eq(ctrl_step(&cf, x, a), 0u);
        ck_assert_uint_eq(ctrl_step(&ci, x, b), 0u);
        cmac_tiles(L, x, tiles);
        for (int j = 0; j < 2; j++) {
            const int f = RLARM_F_MU(j);
            const double tol = RLARM_CMAC_K * 0.5 * tq->tab.scale[f] * (1.0 + 1e-3) + 1e-5;
            ck_assert_double_le(fabs((double)a[j] - (double)b[j]), tol);
            int32_t sum = 0;
            for (int k = 0; k < RLARM_CMAC_K; k++)
                sum += _i & 2 ? tq->i8[f][tiles[k]] : tq->i16[f][tiles[k]];
            const float want = fmaxf(-lim.torque_max, fminf(lim.torque_max, (float)sum * tq->tab.scale[f]));
            ck_assert(b[j] == want);
        }
    }
}
END_TEST

/* The quantizer's definition on hand-made values: round half away from zero,
 * scale from the largest magnitude, symmetric saturation. */
START_TEST(quantize_rule)
{
    const float v[6] = {32767.0f, -32767.0f, 0.5f, -0.5f, 1.49f, 0.0f};
    int16_t q[6];
    const float s = ctrl_quantize_i16(v, 1, 6, q);
    ck_assert_float_eq(s, 1.0f);
    ck_assert_int_eq(q[0], 32767);
    ck_assert_int_eq(q[1], -32767);
    ck_assert_int_eq(q[2], 1);
    ck_assert_int_eq(q[3], -1);
    ck_assert_int_eq(q[4], 1);
    ck_assert_int_eq(q[5], 0);
    const float z[2] = {0.0f, 0.0f};
    ck_assert_float_eq(ctrl_quantize_i16(z, 1, 2, q), 1.0f);
    ck_assert_int_eq(q[0], 0);
    /* int8: the same rule with 127; every other weight (stride 2) */
    const float v8[8] = {-2.54f, 9.0f, 1.0f, 9.0f, 0.031f, 9.0f, -0.011f, 9.0f};
    int8_t q8[4];
    ck_assert_float_eq(ctrl_quantize_i8(v8, 2, 4, q8), (float)((double)2.54f / 127.0));
    ck_assert_int_eq(q8[0], -127);
    ck_assert_int_eq(q8[1], 50); /* 1 / 0.02 */
    ck_assert_int_eq(q8[2], 2);  /* 1.55 rounds up */
    ck_assert_int_eq(q8[3], -1); /* -0.55 away from zero */
    ck_assert_float_eq(ctrl_quantize_i8(z, 1, 2, q8), 1.0f);
}
END_TEST

/* Bad inputs: zero torque, the right flags, counted; a good step clears them. */
static const struct {
    int input;
    float value;
    uint32_t flags;
} bad_inputs[] = {
    {0, NAN, CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE},
    {1, -NAN, CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE},
    {2, INFINITY, CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE},
    {3, -INFINITY, CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE},
    {0, 1e30f, CTRL_FAULT_RANGE},
    {0, -1e30f, CTRL_FAULT_RANGE},
    {1, 3.4e38f, CTRL_FAULT_RANGE},
    {1, RLARM_CTRL_RATE_MAX * 1.0001f, CTRL_FAULT_RANGE},
    {3, -RLARM_CTRL_RATE_MAX * 1.0001f, CTRL_FAULT_RANGE},
    {0, RLARM_CTRL_TH1_MIN - 0.001f, CTRL_FAULT_RANGE},
    {0, RLARM_CTRL_TH1_MAX + 0.001f, CTRL_FAULT_RANGE},
    {2, RLARM_CTRL_TH2_MIN - 0.001f, CTRL_FAULT_RANGE},
    {2, RLARM_CTRL_TH2_MAX + 0.001f, CTRL_FAULT_RANGE},
};

START_TEST(safe_output)
{
    ctrl_instance_t c;
    fill(&direct.layout, 19.0f);
    const ctrl_tables_t *t = _i % 2 ? &tab_i.tab : &tab_f.tab;
    ck_assert_int_eq(ctrl_init(&c, t, &lim), CTRL_OK);
    c.super_on = 0u; /* independent readings, not a trajectory */
    const int row = _i / 2;
    float x[RLARM_INPUTS] = {2.6f, 1.0f, 1.0f, -1.0f}, tau[2] = {7.0f, 7.0f};
    x[bad_inputs[row].input] = bad_inputs[row].value;
    ck_assert_uint_eq(ctrl_step(&c, x, tau), bad_inputs[row].flags);
    ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
    ck_assert_uint_eq(c.faults, 1u);
    ck_assert_uint_eq(c.last_fault, bad_inputs[row].flags);
    x[bad_inputs[row].input] = bad_inputs[row].input % 2 ? 0.0f : 1.0f;
    ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
    ck_assert_uint_eq(c.last_fault, 0u);
    ck_assert(isfinite(tau[0]) && isfinite(tau[1]));
}
END_TEST

/* Every accepted input, however far outside the CMAC (rates up to the bound, the
 * margin of the joint box), gives tiles in range and finite, saturated torques. */
START_TEST(extremes_and_saturation)
{
    ctrl_instance_t c;
    fill(&direct.layout, 40.0f); /* sums up to 160 Nm: saturation certain */
    ck_assert_int_eq(ctrl_init(&c, _i ? &tab_i.tab : &tab_f.tab, &lim), CTRL_OK);
    c.super_on = 0u; /* independent readings, not a trajectory */
    int saturated = 0;
    for (int n = 0; n < 4096; n++) {
        float x[RLARM_INPUTS], tau[2];
        uint32_t tiles[RLARM_CMAC_K];
        for (int i = 0; i < RLARM_INPUTS; i++)
            x[i] = (n >> i) & 1 ? c.in_hi[i] : c.in_lo[i];
        if (n >= 16)
            random_state(&c, n, x);
        ctrl_tiles(&c, x, tiles);
        for (int k = 0; k < RLARM_CMAC_K; k++)
            ck_assert_uint_lt(tiles[k], direct.layout.size);
        ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
        for (int j = 0; j < 2; j++) {
            ck_assert(isfinite(tau[j]));
            ck_assert_float_le(fabsf(tau[j]), lim.torque_max);
            saturated += fabsf(tau[j]) == lim.torque_max;
        }
    }
    ck_assert_int_gt(saturated, 100);
}
END_TEST

/* A NaN in a float table: zero torque and CTRL_FAULT_TABLE, never NaN out. */
START_TEST(nan_table)
{
    ctrl_instance_t c;
    fill(&direct.layout, 1.0f);
    const float x[RLARM_INPUTS] = {2.6f, 0.0f, 1.0f, 0.0f};
    uint32_t tiles[RLARM_CMAC_K];
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &lim), CTRL_OK);
    c.super_on = 0u; /* independent readings, not a trajectory */
    ctrl_tiles(&c, x, tiles);
    tab_f.f32[RLARM_F_MU(1)][tiles[2]] = NAN;
    float tau[2];
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_TABLE);
    ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
}
END_TEST

/* An int16 table whose scale makes the sum overflow (a finite scale, a huge one):
 * zero torque and CTRL_FAULT_TABLE, as the float path, not a saturated 20 Nm. */
START_TEST(int16_overflow)
{
    ctrl_instance_t c;
    ctrl_tables_t t;
    fill(&direct.layout, 1.0f);
    t = tab_i.tab;
    t.scale[RLARM_F_MU(0)] = 3e38f;
    t.crc32 = ctrl_tables_crc32(&t); /* a bad table as exported, not corrupted flash */
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_OK);
    c.super_on = 0u; /* one reading */
    const float x[RLARM_INPUTS] = {2.6f, 0.0f, 1.0f, 0.0f};
    float tau[2] = {7.0f, 7.0f};
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_TABLE);
    ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
    /* the largest scale that cannot overflow K full-scale cells still steps */
    t.scale[RLARM_F_MU(0)] = 1e30f;
    t.crc32 = ctrl_tables_crc32(&t);
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_OK);
    c.super_on = 0u;
    ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
    ck_assert(tau[0] == lim.torque_max);
}
END_TEST

/* ctrl_init refuses inconsistent descriptors and limits. */
START_TEST(init_checks)
{
    ctrl_instance_t c;
    ctrl_tables_t t;
    ctrl_limits_t l;
    fill(&direct.layout, 1.0f);
    t = tab_f.tab;
    t.hashed = 1;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_HASHED);
    t = tab_f.tab;
    t.size = 1000; /* hashed, not a power of two */
    t.hashed = 1;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_LAYOUT);
    t = tab_f.tab;
    t.f32[RLARM_F_MU(1)] = NULL;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_FORMAT);
    t = tab_f.tab;
    t.format = 7;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_FORMAT);
    t = tab_i.tab;
    t.scale[RLARM_F_MU(0)] = NAN;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_FORMAT);
    t = tab_f.tab;
    t.version = CTRL_TABLES_VERSION + 1;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_FORMAT);
    l = lim;
    l.rate_max = INFINITY;
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
    l = lim;
    l.th_min[0] = l.th_max[0] + 1.0f;
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
    l = lim;
    l.rate_max = 1e30f; /* fine cells would overflow */
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
    l = lim;
    l.torque_max = 0.0f;
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
    /* the step's lanes: fine cells of the accepted box in (-2^15, 2^15); Case 2's
     * rate CMAC starts at -12 rad/s with 1 fine cell per rad/s */
    l = lim;
    l.rate_max = 32750.0f; /* fine cells -32738 .. 32762 */
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_OK);
    l.rate_max = 32760.0f; /* the top one 32772 */
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
    /* K * q <= 2^15 per input (a hashed layout, where q may be larger) */
    t = tab_f.tab;
    t.size = 4096;
    t.hashed = 1;
    t.q[0] = 32768u / RLARM_CMAC_K;
    t.crc32 = ctrl_tables_crc32(&t); /* its arrays are the first 4096 cells */
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_OK);
    t.q[0]++;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_LAYOUT);
    /* finite limits whose width is not: with a CMAC so coarse that the fine cells do
     * not overflow, only the width test refuses them (the half-width would be
     * infinite and accept every finite angle) */
    t = tab_f.tab;
    t.width[0] = 1e30f;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_OK);
    l = lim;
    l.th_min[0] = -3e38f;
    l.th_max[0] = 3e38f;
    ck_assert_int_eq(ctrl_init(&c, &t, &l), CTRL_E_LIMITS);
    t.width[2] = 1e30f;
    l = lim;
    l.th_min[1] = -3e38f;
    l.th_max[1] = 3e38f;
    ck_assert_int_eq(ctrl_init(&c, &t, &l), CTRL_E_LIMITS);
    t.width[1] = 1e30f;
    l = lim;
    l.rate_max = 2e38f; /* 2 * rate_max overflows */
    ck_assert_int_eq(ctrl_init(&c, &t, &l), CTRL_E_LIMITS);
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &lim), CTRL_OK);
    c.super_on = 0u; /* independent readings, not a trajectory */
}
END_TEST

/* The refusals of ctrl_init one by one (each condition of its tests decides once). */
START_TEST(init_each_limit)
{
    ctrl_instance_t c;
    ctrl_tables_t t;
    ctrl_limits_t l;
    fill(&direct.layout, 1.0f);
    t = tab_i.tab;
    t.i16[RLARM_F_MU(1)] = NULL;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_FORMAT);
    t = tab_i.tab;
    t.scale[RLARM_F_MU(1)] = 0.0f;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_FORMAT);
    const float bad[] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++) {
        l = lim;
        l.th_min[1] = bad[k];
        ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
        l = lim;
        l.th_max[1] = bad[k];
        ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
        l = lim;
        l.torque_max = bad[k];
        ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
        l = lim;
        l.rate_max = bad[k];
        ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
    }
    l = lim;
    l.rate_max = 0.0f;
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
    l = lim;
    l.th_max[0] = 1e9f; /* only the upper end's fine cell overflows */
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &l), CTRL_E_LIMITS);
}
END_TEST

/* Each of the six step paths (float32, int16 and int8, direct and hashed): a good
 * step, a bad table, and the supervisor's hook latched and off. */
START_TEST(every_path)
{
    static ctab_t t;
    const preset_t *p = _i & 4 ? &hashed : &direct;
    const uint32_t fmt = (uint32_t)_i & 3u; /* CTRL_FMT_F32, _I16, _I8 */
    ctrl_instance_t c;
    fill(&p->layout, 1.0f);
    ctab_build(&t, &p->layout, w, 0.02f, fmt, CTAB_MU);
    ck_assert_int_eq(ctrl_init(&c, &t.tab, &lim), CTRL_OK);
    ck_assert_uint_eq(c.path, (uint32_t)_i);
    float x[RLARM_INPUTS] = {2.6f, 0.0f, 1.0f, 0.0f}, tau[2];
    ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
    x[0] = 3.6f; /* a jump: latched */
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_SENSOR);
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_SENSOR);
    c.super_on = 0u;
    ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
    x[1] = 1e6f;
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_RANGE);
    /* a table that overflows: NaN in a float cell, a huge int16 scale */
    x[1] = 0.0f;
    uint32_t tiles[RLARM_CMAC_K];
    ctrl_tiles(&c, x, tiles);
    if (fmt == CTRL_FMT_F32)
        t.f32[RLARM_F_MU(0)][tiles[0]] = NAN;
    else
        t.tab.scale[RLARM_F_MU(0)] = 3e38f;
    t.tab.crc32 = ctrl_tables_crc32(&t.tab); /* a table bad in use, not corrupted flash */
    ck_assert_int_eq(ctrl_init(&c, &t.tab, &lim), CTRL_OK);
    c.super_on = 0u;
    t.i16[RLARM_F_MU(0)][tiles[0]] = 32767; /* int16, int8: a full cell, so that it overflows */
    t.i8[RLARM_F_MU(0)][tiles[0]] = 127;
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_TABLE);
    ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
    if (fmt == CTRL_FMT_F32)
        t.f32[RLARM_F_MU(0)][tiles[0]] = -INFINITY;
    for (int k = 0; k < RLARM_CMAC_K; k++) {
        t.i16[RLARM_F_MU(0)][tiles[k]] = -32767; /* and towards -inf */
        t.i8[RLARM_F_MU(0)][tiles[k]] = -127;
    }
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_TABLE);
}
END_TEST

/* On-line learning at its edges: tables without every function, int16 tables,
 * parameters the agent refuses, a faulted reading, a table that gives NaN. */
START_TEST(learn_edges)
{
    static ctab_t t;
    static float ram[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
    ctrl_instance_t c;
    learner_params_t par = direct.params;
    fill(&direct.layout, 0.1f);
    ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &lim), CTRL_OK);
    ck_assert_int_eq(ctrl_learn_init(&c, &par, ram, 1u), CTRL_E_LEARN); /* mu only */
    ctab_build(&t, &direct.layout, w, 0.02f, CTRL_FMT_I16, CTAB_ALL);
    ck_assert_int_eq(ctrl_init(&c, &t.tab, &lim), CTRL_OK);
    ck_assert_int_eq(ctrl_learn_init(&c, &par, ram, 1u), CTRL_OK);
    ck_assert_float_eq_tol(ram[RLARM_F_MU(0)], w[RLARM_F_MU(0)], t.tab.scale[RLARM_F_MU(0)]);
    par.alpha = NAN;
    ck_assert_int_eq(ctrl_learn_init(&c, &par, ram, 1u), CTRL_E_LEARN);
    par = direct.params;
    ctab_build(&t, &direct.layout, w, 0.02f, CTRL_FMT_F32, CTAB_ALL);
    ck_assert_int_eq(ctrl_init(&c, &t.tab, &lim), CTRL_OK);
    ck_assert_int_eq(ctrl_learn_init(&c, &par, ram, 1u), CTRL_OK);
    float x[RLARM_INPUTS] = {2.6f, 0.0f, 1.0f, 0.0f}, tau[2];
    ck_assert_uint_eq(ctrl_learn_step(&c, x, 0.0f, AGENT_GO, tau), 0u);
    x[0] = NAN;
    ck_assert_uint_eq(ctrl_learn_step(&c, x, 0.0f, AGENT_GO, tau),
                      CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE);
    x[0] = 2.6f;
    uint32_t tiles[RLARM_CMAC_K];
    ctrl_tiles(&c, x, tiles);
    ram[tiles[0] * RLARM_FUNCS + RLARM_F_MU(1)] = NAN;
    ck_assert_uint_eq(ctrl_learn_step(&c, x, 0.0f, AGENT_GO, tau), CTRL_FAULT_TABLE);
    ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
}
END_TEST

/* The CRC-32 of the core against zlib's check value and a value computed
 * independently (Python: zlib.crc32(struct.pack("<4f", 1, -2, 0.5, 0))). */
START_TEST(crc32_values)
{
    const float v[4] = {1.0f, -2.0f, 0.5f, 0.0f};
    ck_assert_uint_eq(ctrl_crc32(0, "123456789", 9), 0xCBF43926u);
    ck_assert_uint_eq(ctrl_crc32(ctrl_crc32(0, "1234", 4), "56789", 5), 0xCBF43926u);
    ck_assert_uint_eq(ctrl_crc32(0, v, sizeof v), 0xd477b0b2u);
}
END_TEST

/* Corrupted flash is refused at boot: one flipped bit anywhere in an array (or
 * an int16 scale) gives CTRL_E_CRC; the intact tables are accepted. */
START_TEST(corrupt_array_refused)
{
    ctrl_instance_t c;
    fill(_i ? &hashed.layout : &direct.layout, 3.0f);
    const uint32_t n = tab_f.tab.size;
    const uint32_t cells[3] = {0u, n / 2u, n - 1u};
    for (int k = 0; k < 3; k++) {
        uint32_t u;
        memcpy(&u, &tab_f.f32[RLARM_F_MU(k % 2)][cells[k]], 4);
        u ^= 1u << (7 * k + 3);
        memcpy(&tab_f.f32[RLARM_F_MU(k % 2)][cells[k]], &u, 4);
        ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &lim), CTRL_E_CRC);
        u ^= 1u << (7 * k + 3);
        memcpy(&tab_f.f32[RLARM_F_MU(k % 2)][cells[k]], &u, 4);
        ck_assert_int_eq(ctrl_init(&c, &tab_f.tab, &lim), CTRL_OK);
        tab_i.i16[RLARM_F_MU(k % 2)][cells[k]] ^= (int16_t)(1 << k);
        ck_assert_int_eq(ctrl_init(&c, &tab_i.tab, &lim), CTRL_E_CRC);
        tab_i.i16[RLARM_F_MU(k % 2)][cells[k]] ^= (int16_t)(1 << k);
        ck_assert_int_eq(ctrl_init(&c, &tab_i.tab, &lim), CTRL_OK);
    }
    ctrl_tables_t t = tab_i.tab;
    t.scale[RLARM_F_MU(1)] *= 2.0f;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_CRC);
    t = tab_f.tab;
    t.crc32 ^= 0x80000000u;
    ck_assert_int_eq(ctrl_init(&c, &t, &lim), CTRL_E_CRC);
}
END_TEST

Suite *ctrl_suite(void);

Suite *ctrl_suite(void)
{
    Suite *s = suite_create("ctrl");
    TCase *core = tcase_create("core");
    tcase_add_checked_fixture(core, setup, NULL);
    tcase_set_timeout(core, 60);
    tcase_add_loop_test(core, float_equals_cmac_read, 0, 2);
    tcase_add_loop_test(core, int_within_half_step, 0, 4);
    tcase_add_test(core, quantize_rule);
    tcase_add_test(core, int16_overflow);
    suite_add_tcase(s, core);
    TCase *limits = tcase_create("limits");
    tcase_add_checked_fixture(limits, setup, NULL);
    tcase_add_loop_test(limits, safe_output, 0,
                        2 * (int)(sizeof bad_inputs / sizeof bad_inputs[0]));
    tcase_add_loop_test(limits, extremes_and_saturation, 0, 2);
    tcase_add_test(limits, nan_table);
    tcase_add_test(limits, init_checks);
    tcase_add_test(limits, crc32_values);
    tcase_add_loop_test(limits, corrupt_array_refused, 0, 2);
    tcase_add_test(limits, init_each_limit);
    tcase_add_loop_test(limits, every_path, 0, 3); /* direct: f32, i16, i8 */
    tcase_add_loop_test(limits, every_path, 4, 7); /* hashed */
    tcase_add_test(limits, learn_edges);
    suite_add_tcase(s, limits);
    return s;
}
