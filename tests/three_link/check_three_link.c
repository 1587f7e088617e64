/* check_three_link.c - the same core built with RLARM_JOINTS=3 (6 inputs, 3 torques):
 * a new configuration, no new code. Its own runner: every other test is 2-link. */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "rlarm_cmac.h"
#include "rlarm_learner.h"
#include "rlarm_reward.h"

RLARM_STATIC_ASSERT(RLARM_JOINTS == 3, built_for_three_joints);
RLARM_STATIC_ASSERT(RLARM_INPUTS == 6 && RLARM_FUNCS == 7, three_joint_sizes);

static float w[4096 * RLARM_FUNCS];

START_TEST(layout_and_tiles)
{
    const float lo[6] = {0, -12, -2, -12, -2, -12}, width[6] = {1, 4, 1, 4, 1, 4};
    const uint32_t q[6] = {6, 6, 4, 6, 4, 6};
    cmac_layout_t L;
    /* 4 * 6*6*4*6*4*6 = 82,944 cells: too many for 4,096, so hashed */
    ck_assert_int_eq(cmac_layout_init(&L, lo, width, q, 4096u), CMAC_OK);
    ck_assert_uint_eq(L.hashed, 1u);
    const float x[6] = {1.3f, 0.5f, NAN, -INFINITY, 0.1f, 1e30f};
    uint32_t t[RLARM_CMAC_K];
    cmac_tiles(&L, x, t);
    for (int k = 0; k < RLARM_CMAC_K; k++)
        ck_assert_uint_lt(t[k], 4096u);
}
END_TEST

START_TEST(learner_three_torques)
{
    learner_params_t p;
    learner_t l;
    learner_default_params(&p);
    ck_assert_int_eq(learner_init(&l, &p, w, 4096u, 1), LEARNER_OK);
    const uint32_t t[RLARM_CMAC_K] = {1, 2, 3, 4};
    float out[RLARM_FUNCS], tau[3], e[6];
    cmac_read(w, t, out);
    ck_assert_float_eq_tol(out[RLARM_F_SIGMA(2)], 10.0f, 1e-5f);
    prng_t g;
    prng_seed(&g, 1, 54);
    learner_act(out, &g, tau, e);
    for (int j = 0; j < 3; j++) {
        /* e_mu = (tau - mu) / sigma^2 with mu = 0, sigma = 10 */
        ck_assert_float_eq_tol(e[j], tau[j] / 100.0f, 1e-6f);
        ck_assert(isfinite(tau[j]));
    }
    learner_update(&l, t, e, 5.0f);
    cmac_read(w, t, out);
    /* every joint's mu moved by beta * eps * e_mu (the K tiles are distinct) */
    for (int j = 0; j < 3; j++)
        ck_assert_float_eq_tol(out[RLARM_F_MU(j)], 0.1f * 5.0f * e[j], 1e-5f);
}
END_TEST

/* Three joints, three sets of bounds: each weight stops at its own joint's. */
START_TEST(learner_per_joint_clipping)
{
    learner_params_t p;
    learner_t l;
    learner_default_params(&p);
    const float mu[3] = {20.0f, 5.0f, 1.5f}, lo[3] = {0.5f, 0.125f, 0.0625f},
                hi[3] = {10.0f, 2.5f, 1.0f};
    for (int j = 0; j < 3; j++) {
        p.mu_max[j] = mu[j];
        p.sigma_min[j] = lo[j];
        p.sigma_max[j] = p.sigma_init[j] = hi[j];
    }
    ck_assert_int_eq(learner_init(&l, &p, w, 4096u, 1), LEARNER_OK);
    const uint32_t t[RLARM_CMAC_K] = {9, 10, 11, 12};
    /* mu up, sigma down, hard */
    const float e[6] = {1e3f, 1e3f, 1e3f, -1e3f, -1e3f, -1e3f};
    for (int i = 0; i < 3; i++)
        learner_update(&l, t, e, 1e4f);
    for (int j = 0; j < 3; j++) {
        ck_assert_float_eq(w[10 * RLARM_FUNCS + RLARM_F_MU(j)], mu[j] / 4.0f);
        ck_assert_float_eq(w[10 * RLARM_FUNCS + RLARM_F_SIGMA(j)], lo[j] / 4.0f);
    }
    learner_reset(&l);
    const float f[6] = {-1e3f, -1e3f, -1e3f, 1e3f, 1e3f, 1e3f};
    for (int i = 0; i < 3; i++)
        learner_update(&l, t, f, 1e4f);
    float out[RLARM_FUNCS];
    cmac_read(w, t, out);
    for (int j = 0; j < 3; j++) {
        ck_assert_float_eq(out[RLARM_F_MU(j)], -mu[j]);
        ck_assert_float_eq(out[RLARM_F_SIGMA(j)], hi[j]);
    }
}
END_TEST

START_TEST(reward_three_joints)
{
    rl_event_t ev = {RL_EV_NONE, 0, {11.0f, -12.0f, 10.5f}};
    ck_assert_float_eq(reward_schedule(&ev), -10.0f); /* every joint above 10 rad/s */
    ev.thd[2] = 9.0f;
    ck_assert_float_eq(reward_schedule(&ev), 0.0f);
    ev.kind = RL_EV_LIMIT;
    ev.joint = 2;
    ck_assert_float_eq_tol(reward_schedule(&ev), -45.0f, 1e-5f);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("three_link");
    TCase *c = tcase_create("core");
    tcase_add_test(c, layout_and_tiles);
    tcase_add_test(c, learner_three_torques);
    tcase_add_test(c, learner_per_joint_clipping);
    tcase_add_test(c, reward_three_joints);
    suite_add_tcase(s, c);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    const int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
