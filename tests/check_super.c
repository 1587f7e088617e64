/*
 * check_super.c - the sensor supervisor (rlarm_super.h) by hand: each rule at its
 * tolerance and just beyond, the latch and its clearing, the hook in ctrl_step.
 * (tests/super_study.c measures it in closed loop.)
 */
#include <check.h>
#include <math.h>
#include <string.h>

#include "io/ctab.h"
#include "rlarm_ctrl.h"
#include "rlarm_super.h"

/* A reading that moves at rates w1, w2 from angles th1, th2. */
static void reading(float x[RLARM_INPUTS], float th1, float w1, float th2, float w2)
{
    x[0] = th1;
    x[1] = w1;
    x[2] = th2;
    x[3] = w2;
}

/* A consistent trajectory passes; one of each rule beyond its tolerance latches the
 * rule's flag, and the latch holds for good readings after it. */
START_TEST(rules)
{
    super_t s;
    float x[RLARM_INPUTS];
    const float dt = SUPER_DT;
    /* constant rates: position = integral of the rates, exactly as the rule */
    super_reset(&s);
    for (int k = 0; k < 50; k++) {
        reading(x, 2.0f + 1.5f * dt * (float)k, 1.5f, -0.5f - 3.0f * dt * (float)k, -3.0f);
        ck_assert_uint_eq(super_check(&s, x, 0u), 0u);
    }
    const struct {
        float th1, w1;   /* the second reading (the first: 2.0 rad, 1.0 rad/s) */
        uint32_t flag;   /* 0: passes */
    } c[] = {
        {2.0f + 1.0f * dt + 0.9f * SUPER_POS_TOL, 1.0f, 0u},
        {2.0f + 1.0f * dt + 1.1f * SUPER_POS_TOL, 1.0f, SUPER_F_PATH},
        {2.0f, 1.0f, SUPER_F_PATH * (1.0f * dt > SUPER_POS_TOL)}, /* stuck, slow */
        {2.0f, 5.0f, SUPER_F_PATH},                     /* stuck position, live rate */
        {2.0f + 5.0f * dt, 0.0f, SUPER_F_PATH},         /* the rate reads 0 */
        {2.0f + 1.0f * dt, -1.5f, SUPER_F_PATH},        /* the rate turns to the wrong sign */
        {2.0f + 1.2f * SUPER_RATE_LIMIT * dt, 1.0f, SUPER_F_PATH | SUPER_F_JUMP},
        {2.0f + 1.0f * dt, 1.0f + 1.1f * SUPER_ACCEL_LIMIT * dt,
         SUPER_F_PATH | SUPER_F_ACCEL},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        super_reset(&s);
        reading(x, 2.0f, 1.0f, 0.0f, 0.0f);
        ck_assert_uint_eq(super_check(&s, x, 0u), 0u); /* no history: not checked */
        reading(x, c[i].th1, c[i].w1, 0.0f, 0.0f);
        ck_assert_msg(super_check(&s, x, 0u) == c[i].flag, "case %zu: %x", i, s.latched);
        if (c[i].flag) {
            ck_assert_uint_eq(s.latched_at, 2u);
            /* latched: a good reading after it is still refused */
            reading(x, c[i].th1, 0.0f, 0.0f, 0.0f);
            ck_assert_uint_eq(super_check(&s, x, 0u) & c[i].flag, c[i].flag);
        }
    }
}
END_TEST

/* Bit-identical readings latch SUPER_F_FROZEN after SUPER_FROZEN_STEPS periods under
 * torque, never without torque; a control-step fault latches SUPER_F_INPUT; only
 * super_reset clears the latch. */
START_TEST(frozen_input_and_reset)
{
    super_t s;
    float x[RLARM_INPUTS];
    const float tau_on[2] = {1.0f, 0.0f}, tau_off[2] = {0.0f, 0.0f};
    reading(x, 2.0f, 0.0f, 0.5f, 0.0f);
    super_reset(&s);
    for (int k = 0; k < 20; k++) {
        ck_assert_uint_eq(super_check(&s, x, 0u), 0u);
        super_output(&s, tau_off);
    }
    super_reset(&s);
    uint32_t got = 0;
    int k = 0;
    while (!got && k < 20) {
        got = super_check(&s, x, 0u);
        super_output(&s, tau_on);
        k++;
    }
    ck_assert_uint_eq(got, SUPER_F_FROZEN);
    ck_assert_int_eq(k, (int)SUPER_FROZEN_STEPS + 1); /* the first reading has no history */
    super_reset(&s);
    ck_assert_uint_eq(s.latched, 0u);
    ck_assert_uint_eq(super_check(&s, x, CTRL_FAULT_NONFINITE), SUPER_F_INPUT);
    ck_assert_uint_eq(super_check(&s, x, 0u), SUPER_F_INPUT);
    super_reset(&s);
    ck_assert_uint_eq(super_check(&s, x, 0u), 0u);
}
END_TEST

/* In ctrl_step: a latched supervisor gives 0 Nm and CTRL_FAULT_SENSOR on every step
 * until ctrl_reset; with super_on = 0 the same readings step normally. */
START_TEST(hook_in_ctrl_step)
{
    static ctab_t ct;
    static float w[64 * RLARM_FUNCS];
    cmac_layout_t L;
    const float lo[RLARM_INPUTS] = {0.5f, -12.0f, -2.5f, -12.0f};
    const float width[RLARM_INPUTS] = {1.0f, 4.0f, 1.0f, 4.0f};
    const uint32_t q[RLARM_INPUTS] = {6, 6, 6, 6};
    ck_assert_int_eq(cmac_layout_init(&L, lo, width, q, 64), CMAC_OK);
    for (size_t i = 0; i < sizeof w / sizeof w[0]; i++)
        w[i] = 0.25f;
    ctab_build(&ct, &L, w, SUPER_DT, CTRL_FMT_F32, CTAB_MU);
    ctrl_instance_t c;
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    ck_assert_int_eq(ctrl_init(&c, &ct.tab, &lim), CTRL_OK);
    ck_assert_uint_eq(c.super_on, 1u); /* on by default */
    float x[RLARM_INPUTS], tau[2];
    reading(x, 2.0f, 0.0f, 0.5f, 0.0f);
    ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
    reading(x, 2.5f, 0.0f, 0.5f, 0.0f); /* a jump the rates do not explain */
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_SENSOR);
    ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
    ck_assert_uint_eq(ctrl_step(&c, x, tau), CTRL_FAULT_SENSOR);
    reading(x, NAN, 0.0f, 0.5f, 0.0f);
    ck_assert_uint_eq(ctrl_step(&c, x, tau),
                      CTRL_FAULT_SENSOR | CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE);
    ctrl_reset(&c);
    reading(x, 2.5f, 0.0f, 0.5f, 0.0f);
    ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
    ck_assert(tau[0] != 0.0f);
    c.super_on = 0u;
    reading(x, 2.0f, 0.0f, 0.5f, 0.0f);
    ck_assert_uint_eq(ctrl_step(&c, x, tau), 0u);
}
END_TEST

Suite *super_suite(void);

Suite *super_suite(void)
{
    Suite *s = suite_create("super");
    TCase *t = tcase_create("core");
    tcase_add_test(t, rules);
    tcase_add_test(t, frozen_input_and_reset);
    tcase_add_test(t, hook_in_ctrl_step);
    suite_add_tcase(s, t);
    return s;
}
