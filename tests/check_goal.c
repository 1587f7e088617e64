/* check_goal.c - the goal module's sine and cosine, and the tip, against double
 * precision libm and the simulator's own kinematics. */
#include <check.h>
#include <math.h>

#include "rlarm_goal.h"
#include "sim/arm.h"

/* Error of goal_sincosf against libm in double, over the arm's range densely and
 * out to the documented 1e4 rad. */
START_TEST(sincos_accuracy)
{
    double worst = 0;
    for (int i = -200000; i <= 200000; i++) {
        const float x = i < -100000 || i > 100000 ? (float)i * 0.0999f : (float)i * 1e-4f;
        float s, c;
        goal_sincosf(x, &s, &c);
        worst = fmax(worst, fabs((double)s - sin((double)x)));
        worst = fmax(worst, fabs((double)c - cos((double)x)));
    }
    ck_assert_double_lt(worst, 2e-7);
}
END_TEST

START_TEST(sincos_nonfinite)
{
    const float bad[] = {NAN, INFINITY, -INFINITY, 1e4f, -1e4f, 3e38f};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        float s = 0, c = 0;
        goal_sincosf(bad[i], &s, &c);
        ck_assert(isnan(s) && isnan(c));
    }
}
END_TEST

/* Quadrant edges: the switch of the reduction, on both sides of each multiple of pi/2. */
START_TEST(sincos_quadrants)
{
    for (int q = -8; q <= 8; q++)
        for (int side = -1; side <= 1; side += 2) {
            const double x = q * 1.5707963267948966 + side * 1e-3;
            float s, c;
            goal_sincosf((float)x, &s, &c);
            ck_assert_double_eq_tol(s, sin((double)(float)x), 3e-7);
            ck_assert_double_eq_tol(c, cos((double)(float)x), 3e-7);
        }
}
END_TEST

/* The tip of goal_tip against the simulator's forward kinematics (double). */
START_TEST(tip_matches_fk)
{
    const goal_geom_t g = {GOAL_ENC_ERROR, {(float)ARM_L1, (float)ARM_L2}};
    ck_assert_int_eq(goal_geom_check(&g), GOAL_OK);
    for (int i = 0; i <= 40; i++)
        for (int j = 0; j <= 40; j++) {
            const double th[2] = {0.7853981633974483 + i * 4.71238898038469 / 40,
                                  -2.356194490192345 + j * 4.71238898038469 / 40};
            const float thf[2] = {(float)th[0], (float)th[1]};
            const double thr[2] = {thf[0], thf[1]};
            double elbow[2], tip[2];
            float t[2];
            arm_fk(thr, elbow, tip);
            goal_tip(&g, thf, t);
            ck_assert_double_eq_tol(t[0], tip[0], 2e-7);
            ck_assert_double_eq_tol(t[1], tip[1], 2e-7);
        }
}
END_TEST

START_TEST(geom_check)
{
    goal_geom_t g = {GOAL_ENC_ABS, {0.3f, 0.2f}};
    ck_assert_int_eq(goal_geom_check(&g), GOAL_OK);
    g.enc = 2;
    ck_assert_int_eq(goal_geom_check(&g), GOAL_E_ENC);
    g.enc = GOAL_ENC_ERROR;
    g.link[1] = 0.0f;
    ck_assert_int_eq(goal_geom_check(&g), GOAL_E_LINK);
    g.link[1] = NAN;
    ck_assert_int_eq(goal_geom_check(&g), GOAL_E_LINK);
    g.link[1] = INFINITY;
    ck_assert_int_eq(goal_geom_check(&g), GOAL_E_LINK);
}
END_TEST

Suite *goal_suite(void)
{
    Suite *s = suite_create("goal");
    TCase *t = tcase_create("core");
    tcase_add_test(t, sincos_accuracy);
    tcase_add_test(t, sincos_nonfinite);
    tcase_add_test(t, sincos_quadrants);
    tcase_add_test(t, tip_matches_fk);
    tcase_add_test(t, geom_check);
    suite_add_tcase(s, t);
    return s;
}
