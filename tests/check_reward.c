/* check_reward.c - Section 7's schedule, case by case, with hand-computed values. */
#include <check.h>
#include <math.h>

#include "rlarm_reward.h"

static float r_of(rl_event_kind_t k, int joint, float a, float b)
{
    const rl_event_t ev = {k, joint, {a, b}};
    return reward_schedule(&ev);
}

START_TEST(success)
{
    /* 50 + 50 e^-(|a|+|b|) */
    ck_assert_float_eq_tol(r_of(RL_EV_SUCCESS, 0, 0.0f, 0.0f), 100.0f, 1e-5f);
    ck_assert_float_eq_tol(r_of(RL_EV_SUCCESS, 0, 1.0f, -1.0f), 50.0f + 50.0f * 0.135335283f, 1e-4f);
    ck_assert_float_eq_tol(r_of(RL_EV_SUCCESS, 0, 20.0f, 20.0f), 50.0f, 1e-4f);
    ck_assert(reward_terminal(RL_EV_SUCCESS));
}
END_TEST

START_TEST(collision)
{
    /* -5 |thdot| of the link involved, at most -50 */
    ck_assert_float_eq_tol(r_of(RL_EV_OBSTACLE, 0, 3.0f, 9.0f), -15.0f, 1e-5f);
    ck_assert_float_eq_tol(r_of(RL_EV_OBSTACLE, 1, 3.0f, -9.0f), -45.0f, 1e-5f);
    ck_assert_float_eq_tol(r_of(RL_EV_LIMIT, 1, 30.0f, -12.0f), -50.0f, 1e-5f);
    ck_assert_float_eq_tol(r_of(RL_EV_LIMIT, 0, -2.0f, 0.0f), -10.0f, 1e-5f);
    ck_assert_float_eq(r_of(RL_EV_LIMIT, 0, NAN, 0.0f), -50.0f);
    ck_assert_float_eq_tol(r_of(RL_EV_OBSTACLE, 7, 1.0f, 4.0f), -5.0f, 1e-5f); /* bad joint: 0 */
    ck_assert_float_eq_tol(r_of(RL_EV_OBSTACLE, -1, 1.0f, 4.0f), -5.0f, 1e-5f); /* and below */
    ck_assert(reward_terminal(RL_EV_OBSTACLE) && reward_terminal(RL_EV_LIMIT));
}
END_TEST

START_TEST(speed_and_nothing)
{
    /* both above 10 rad/s: -10, and the trial goes on */
    ck_assert_float_eq(r_of(RL_EV_NONE, 0, 10.5f, -11.0f), -10.0f);
    ck_assert_float_eq(r_of(RL_EV_NONE, 0, 10.5f, 9.0f), 0.0f);
    ck_assert_float_eq(r_of(RL_EV_NONE, 0, 10.0f, 10.0f), 0.0f);
    ck_assert_float_eq(r_of(RL_EV_NONE, 0, 0.0f, 0.0f), 0.0f);
    ck_assert(!reward_terminal(RL_EV_NONE));
}
END_TEST

Suite *reward_suite(void)
{
    Suite *s = suite_create("reward");
    TCase *c = tcase_create("core");
    tcase_add_test(c, success);
    tcase_add_test(c, collision);
    tcase_add_test(c, speed_and_nothing);
    suite_add_tcase(s, c);
    return s;
}
