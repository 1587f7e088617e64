/*
 * check_ctrl_goal.c - the goal build's controller (RLARM_GOAL_INPUTS = 2,
 * rlarm_ctrl.h step 0), built with the goal build's flags (make check-ctrl-goal):
 *   - ctrl_set_dest accepts exactly the finite destinations within +/- dest_max
 *     and keeps the old one otherwise; no step runs before one is set;
 *   - inside ctrl_step the goal inputs are goal_inputs' (the trainer's function):
 *     the torques equal, bit for bit, the sum over cmac_tiles of the input that
 *     goal_inputs completes (float32; int16 and int8: the integers' int32 sum
 *     times the scale), for both encodings, direct and hashed layouts;
 *   - non-finite or out-of-box sensors give zero torques and the fault flags, and
 *     every torque is finite and within the limit, for extreme destinations too;
 *   - ctrl_init refuses a bad goal geometry (CTRL_E_GOAL), a bad dest_max and one
 *     whose goal inputs would overflow the step's lanes (CTRL_E_LIMITS), and the
 *     CRC covers the geometry (CTRL_E_CRC).
 */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "rlarm_cmac.h"
#include "rlarm_ctrl.h"
#include "rlarm_goal.h"
#include "rlarm_prng.h"
#include "io/ctab.h"

#if RLARM_GOAL_INPUTS != 2
#error "check_ctrl_goal.c is built with -DRLARM_GOAL_INPUTS=2"
#endif

static float w[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static ctab_t tab;
static prng_t g;
static ctrl_limits_t lim;
static const float LINKS[2] = {0.23f, 0.25f}; /* the arm's (PAPER-NOTES) */

/* The case2 joint inputs and goal inputs of gq elements of 0.16 m from -0.48 m, in
 * size cells (0: direct). */
static void layout(cmac_layout_t *L, uint32_t gq, uint32_t size)
{
    const float lo[RLARM_INPUTS] = {0.785398163f, -12.0f, -2.356194490f, -12.0f, -0.48f, -0.48f};
    const float width[RLARM_INPUTS] = {0.5f, 4.0f, 0.5f, 4.0f, 0.16f, 0.16f};
    const uint32_t q[RLARM_INPUTS] = {12u, 6u, 12u, 6u, gq, gq};
    uint32_t direct = (uint32_t)RLARM_CMAC_K;
    for (int i = 0; i < RLARM_INPUTS; i++)
        direct *= q[i];
    ck_assert_int_eq(cmac_layout_init(L, lo, width, q, size ? size : direct), CMAC_OK);
}

/* Weights uniform in [-a, a], the descriptor in format fmt with goal encoding enc. */
static void build(const cmac_layout_t *L, float a, uint32_t fmt, uint32_t enc)
{
    for (uint32_t i = 0; i < L->size * RLARM_FUNCS; i++)
        w[i] = a * (2.0f * prng_uniform(&g) - 1.0f);
    ctab_build(&tab, L, w, 0.02f, fmt, CTAB_MU);
    const goal_geom_t geom = {enc, {LINKS[0], LINKS[1]}};
    ctab_set_goal(&tab, &geom);
}

/* The reference torques of joint readings x toward d: goal_inputs completes the
 * CMAC input, cmac_tiles and the sums of rlarm_ctrl.h step 3, saturated. */
static void reference(const ctrl_instance_t *c, const float x[RLARM_STATE], const float d[2],
                      float tau[RLARM_JOINTS])
{
    float xin[RLARM_INPUTS];
    uint32_t tiles[RLARM_CMAC_K];
    memcpy(xin, x, sizeof(float) * RLARM_STATE);
    goal_inputs(&tab.tab.goal, d, xin);
    cmac_tiles(&c->layout, xin, tiles);
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const uint32_t f = (uint32_t)RLARM_F_MU(j);
        float acc = tab.tab.format == CTRL_FMT_F32 ? tab.f32[f][tiles[0]] : 0.0f;
        int32_t sum = 0;
        for (int k = 0; k < RLARM_CMAC_K; k++) {
            if (tab.tab.format == CTRL_FMT_F32 && k > 0)
                acc += tab.f32[f][tiles[k]];
            sum += tab.tab.format == CTRL_FMT_I16 ? tab.i16[f][tiles[k]]
                   : tab.tab.format == CTRL_FMT_I8 ? tab.i8[f][tiles[k]] : 0;
        }
        if (tab.tab.format != CTRL_FMT_F32)
            acc = (float)sum * tab.tab.scale[f];
        tau[j] = fmaxf(-lim.torque_max, fminf(lim.torque_max, acc));
    }
}

static float uniform(float a, float b)
{
    return a + (b - a) * prng_uniform(&g);
}

static void setup(void)
{
    ctrl_limits_default(&lim);
    prng_seed(&g, 12u, 9u);
}

START_TEST(set_dest_validation)
{
    cmac_layout_t L;
    layout(&L, 6u, 16384u);
    build(&L, 1.0f, CTRL_FMT_F32, GOAL_ENC_ERROR);
    static ctrl_instance_t c;
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_OK);
    float x[RLARM_STATE] = {2.6f, 0.0f, 1.0f, 0.0f}, tau[2] = {5.0f, 5.0f};
    /* no destination yet: no torque */
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_NODEST);
    ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
    const float m = lim.dest_max;
    const float bad[][2] = {{NAN, 0.0f}, {0.0f, -NAN}, {INFINITY, 0.0f}, {0.0f, -INFINITY},
                            {nextafterf(m, 2.0f * m), 0.0f}, {0.0f, -nextafterf(m, 2.0f * m)},
                            {1e30f, 1e30f}, {-3e38f, 0.0f}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ck_assert_int_eq(ctrl_set_dest(&c, bad[i]), CTRL_E_DEST);
        ck_assert_uint_eq(c.have_dest, 0u);
    }
    const float good[][2] = {{0.0f, 0.0f}, {m, -m}, {-m, m}, {-0.193f, 0.395f}, {-0.0f, 1e-30f}};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        ck_assert_int_eq(ctrl_set_dest(&c, good[i]), CTRL_OK);
        ck_assert(c.dest[0] == good[i][0] && c.dest[1] == good[i][1]);
    }
    /* a refused destination keeps the last one: the same torques as before */
    const float d[2] = {0.3f, 0.1f};
    ck_assert_int_eq(ctrl_set_dest(&c, d), CTRL_OK);
    c.super_on = 0u;
    float t0[2], t1[2];
    ck_assert_uint_eq(ctrl_step(&c, x, t0), 0u);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        ck_assert_int_eq(ctrl_set_dest(&c, bad[i]), CTRL_E_DEST);
    ck_assert(c.dest[0] == d[0] && c.dest[1] == d[1]);
    ck_assert_uint_eq(ctrl_step(&c, x, t1), 0u);
    ck_assert_mem_eq(t0, t1, sizeof t0);
    /* ctrl_reset keeps it (the target is the application's, not the trial's) */
    ctrl_reset(&c);
    ck_assert_uint_eq(ctrl_step(&c, x, t1), 0u);
    ck_assert_mem_eq(t0, t1, sizeof t0);
    /* a narrower dest_max */
    ctrl_limits_t l = lim;
    l.dest_max = 0.5f;
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &l), CTRL_OK);
    const float far[2] = {0.6f, 0.0f};
    ck_assert_int_eq(ctrl_set_dest(&c, far), CTRL_E_DEST);
}
END_TEST

/* _i: bit 0 hashed, bits 1-2 the format, bit 3 the absolute encoding. */
START_TEST(goal_inputs_inside_step)
{
    const int hashed = _i & 1;
    const uint32_t fmt = ((uint32_t)_i >> 1) & 3u, enc = _i & 8 ? GOAL_ENC_ABS : GOAL_ENC_ERROR;
    cmac_layout_t L;
    layout(&L, hashed ? 6u : 3u, hashed ? 16384u : 0u); /* direct: 186,624 cells, strides below 2^15 */
    ck_assert_uint_eq(L.hashed, (uint32_t)hashed);
    build(&L, 8.0f, fmt, enc);
    static ctrl_instance_t c;
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_OK);
    c.super_on = 0u; /* independent readings */
    unsigned sat = 0;
    for (int n = 0; n < 20000; n++) {
        float x[RLARM_STATE], d[2], tau[2], ref[2];
        for (int i = 0; i < RLARM_STATE; i++)
            x[i] = n % 13 == 0 ? (n / 13 % 2 ? c.in_hi[i] : c.in_lo[i]) : uniform(c.in_lo[i], c.in_hi[i]);
        for (int i = 0; i < 2; i++) /* a quarter at the edges of the accepted box */
            d[i] = n % 4 == 0 ? (n / 4 % 2 ? lim.dest_max : -lim.dest_max) : uniform(-0.6f, 0.6f);
        ck_assert_int_eq(ctrl_set_dest(&c, d), CTRL_OK);
        ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
        reference(&c, x, d, ref);
        for (int j = 0; j < 2; j++) {
            ck_assert_msg(rlarm_f2u(tau[j]) == rlarm_f2u(ref[j]) || (tau[j] == 0.0f && ref[j] == 0.0f),
                          "step %d joint %d: tau %a, reference %a", n, j, (double)tau[j], (double)ref[j]);
            sat += fabsf(tau[j]) == lim.torque_max;
        }
    }
    ck_assert_uint_lt(sat, 40000u); /* not every torque saturated: the sums were compared */
}
END_TEST

/* Non-finite and out-of-box sensors, extreme destinations: finite torques within
 * the limit always, zero and the right flag on a fault. */
START_TEST(bad_sensors)
{
    cmac_layout_t L;
    layout(&L, 6u, 16384u);
    build(&L, 30.0f, CTRL_FMT_I8, GOAL_ENC_ERROR);
    static ctrl_instance_t c;
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_OK);
    const float specials[] = {NAN, -NAN, INFINITY, -INFINITY, 3e38f, -3e38f, 1e4f, -1e4f, 0.0f};
    const int ns = (int)(sizeof specials / sizeof specials[0]);
    const float d0[2] = {0.1f, 0.4f};
    ck_assert_int_eq(ctrl_set_dest(&c, d0), CTRL_OK);
    unsigned faults = 0, good = 0;
    for (int n = 0; n < 20000; n++) {
        float x[RLARM_STATE], tau[2] = {7.0f, 7.0f};
        for (int i = 0; i < RLARM_STATE; i++)
            x[i] = uniform(c.in_lo[i], c.in_hi[i]);
        const int bad = n % 3 ? n % RLARM_STATE : -1;
        if (bad >= 0)
            x[bad] = specials[n % ns];
        const float d[2] = {n % 5 ? uniform(-1.0f, 1.0f) : specials[n % ns], uniform(-1.0f, 1.0f)};
        (void)ctrl_set_dest(&c, d); /* a refused one keeps the last */
        c.super_on = (uint32_t)(n % 2);
        if (n % 2)
            ctrl_reset(&c); /* the supervisor from a fresh history: only this reading */
        const uint32_t fl = ctrl_step(&c, x, tau);
        for (int j = 0; j < 2; j++) {
            ck_assert(isfinite(tau[j]) && fabsf(tau[j]) <= lim.torque_max);
            if (fl)
                ck_assert(tau[j] == 0.0f);
        }
        const int nonfinite = bad >= 0 && !isfinite(x[bad]);
        const int outside = bad >= 0 && !(x[bad] >= c.in_lo[bad] && x[bad] <= c.in_hi[bad]);
        if (nonfinite)
            ck_assert_uint_eq(fl & (CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE),
                              CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE);
        else if (outside)
            ck_assert_uint_eq(fl & (CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE), CTRL_FAULT_RANGE);
        else
            ck_assert_uint_eq(fl, 0u);
        faults += fl != 0;
        good += fl == 0;
    }
    ck_assert_uint_gt(faults, 5000u);
    ck_assert_uint_gt(good, 5000u);
    printf("robust: goal ctrl: 20000 steps (%u good, %u faulted), non-finite sensors and "
           "destinations, torques finite and within the limit on every one\n", good, faults);
}
END_TEST

START_TEST(init_checks)
{
    cmac_layout_t L;
    layout(&L, 6u, 16384u);
    build(&L, 1.0f, CTRL_FMT_F32, GOAL_ENC_ERROR);
    static ctrl_instance_t c;
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_OK);
    /* the CRC covers the geometry */
    tab.tab.goal.link[1] = 0.3f;
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_E_CRC);
    /* a geometry goal_geom_check refuses, its CRC made to match */
    const goal_geom_t bad[] = {{7u, {0.23f, 0.25f}}, {GOAL_ENC_ERROR, {0.0f, 0.25f}},
                               {GOAL_ENC_ERROR, {0.23f, NAN}}, {GOAL_ENC_ABS, {-1.0f, 0.25f}}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ctab_set_goal(&tab, &bad[i]);
        ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_E_GOAL);
    }
    const goal_geom_t ok = {GOAL_ENC_ERROR, {0.23f, 0.25f}};
    ctab_set_goal(&tab, &ok);
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_OK);
    const float bad_max[] = {0.0f, -1.0f, NAN, INFINITY, 3e38f};
    for (size_t i = 0; i < sizeof bad_max / sizeof bad_max[0]; i++) {
        ctrl_limits_t l = lim;
        l.dest_max = bad_max[i];
        ck_assert_int_eq(ctrl_init(&c, &tab.tab, &l), CTRL_E_LIMITS);
    }
    /* goal inputs whose fine cells would pass 2^15: |D - tip| up to 2000.48 m from
     * lo = -0.48 m in fine cells of 0.16 / K m, 50,024 of them */
    ctrl_limits_t l = lim;
    l.dest_max = 2000.0f;
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &l), CTRL_E_LIMITS);
    /* links so long that the reach overflows the bound */
    const goal_geom_t huge = {GOAL_ENC_ERROR, {3e38f, 3e38f}};
    ctab_set_goal(&tab, &huge);
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_E_LIMITS);
    /* the absolute encoding needs no reach: the bound is dest_max */
    const goal_geom_t abs_long = {GOAL_ENC_ABS, {3e38f, 3e38f}};
    ctab_set_goal(&tab, &abs_long);
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_OK);
    ck_assert(c.in_hi[RLARM_STATE] == lim.dest_max && c.in_lo[RLARM_STATE + 1] == -lim.dest_max);
}
END_TEST

/* On-line learning in a goal build: the agent gets the same goal inputs. */
START_TEST(learn_step_goal)
{
    cmac_layout_t L;
    layout(&L, 6u, 16384u);
    for (uint32_t i = 0; i < L.size * RLARM_FUNCS; i++)
        w[i] = 0.01f * (2.0f * prng_uniform(&g) - 1.0f);
    for (uint32_t cell = 0; cell < L.size; cell++)
        for (int j = 0; j < RLARM_JOINTS; j++)
            w[cell * RLARM_FUNCS + (uint32_t)RLARM_F_SIGMA(j)] = 1.0f;
    ctab_build(&tab, &L, w, 0.02f, CTRL_FMT_F32, CTAB_ALL);
    const goal_geom_t geom = {GOAL_ENC_ERROR, {LINKS[0], LINKS[1]}};
    ctab_set_goal(&tab, &geom);
    static ctrl_instance_t c;
    static float ram[16384u * RLARM_FUNCS];
    ck_assert_int_eq(ctrl_init(&c, &tab.tab, &lim), CTRL_OK);
    learner_params_t p;
    learner_default_params(&p);
    ck_assert_int_eq(ctrl_learn_init(&c, &p, ram, CTRL_LEARN_SEED), CTRL_OK);
    float x[RLARM_STATE] = {2.6f, 0.0f, 1.0f, 0.0f}, tau[2];
    ck_assert_uint_eq(ctrl_learn_step(&c, x, 0.0f, AGENT_GO, tau), CTRL_FAULT_NODEST);
    const float d[2] = {0.2f, 0.3f};
    ck_assert_int_eq(ctrl_set_dest(&c, d), CTRL_OK);
    for (int n = 0; n < 50; n++) {
        ck_assert_uint_eq(ctrl_learn_step(&c, x, -1.0f, AGENT_GO, tau), 0u);
        ck_assert(isfinite(tau[0]) && isfinite(tau[1]));
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("ctrl_goal");
    TCase *t = tcase_create("goal");
    tcase_add_checked_fixture(t, setup, NULL);
    tcase_set_timeout(t, 120);
    tcase_add_test(t, set_dest_validation);
    tcase_add_loop_test(t, goal_inputs_inside_step, 0, 6);  /* error: f32, i16, i8 x direct, hashed */
    tcase_add_loop_test(t, goal_inputs_inside_step, 8, 14); /* abs */
    tcase_add_test(t, bad_sensors);
    tcase_add_test(t, init_checks);
    tcase_add_test(t, learn_step_goal);
    suite_add_tcase(s, t);
    return s;
}

int main(void)
{
    SRunner *r = srunner_create(suite());
    srunner_run_all(r, CK_NORMAL);
    const int failed = srunner_ntests_failed(r);
    srunner_free(r);
    return failed ? 1 : 0;
}
