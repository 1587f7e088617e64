/* check_nlink.c - the planar n-link arm (sim/nlink.h): energy by hand, holding
 * torques by hand, Lagrange's equations from the energy alone, rest, RK4's order,
 * and the two-link case against the fast `rigid` code of sim/arm.c. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "sim/arm.h"
#include "sim/nlink.h"

static nlink_dyn_t dyn_of(int three)
{
    nlink_arm_t a;
    nlink_dyn_t d;
    if (three)
        nlink_three_arm(&a);
    else
        nlink_paper_arm(&a);
    ck_assert_int_eq(nlink_check(&a), 0);
    nlink_prepare(&a, &d);
    return d;
}

/* The three-link arm's masses by hand: position along the straight arm (m) and kg. */
static const double three_mass_x[5][2] = {
    {0.115, 1.6},  /* link 1, uniform */
    {0.23, 0.5},   /* elbow motor at joint 2 */
    {0.305, 0.36}, /* link 2, uniform, 0.23 + 0.15 / 2 */
    {0.43, 0.24},  /* link 3, uniform, 0.38 + 0.10 / 2 */
    {0.48, 0.3},   /* tip mass */
};

START_TEST(test_energy_by_hand)
{
    nlink_dyn_t d = dyn_of(1);
    double first = 0.0, second = 0.0;
    for (int k = 0; k < 5; k++) {
        first += three_mass_x[k][1] * three_mass_x[k][0];
        second += three_mass_x[k][1] * three_mass_x[k][0] * three_mass_x[k][0];
    }
    /* the rods' own inertia about their centres, m l^2 / 12 */
    second += (1.6 * 0.23 * 0.23 + 0.36 * 0.15 * 0.15 + 0.24 * 0.10 * 0.10) / 12.0;
    /* hanging straight down, spun rigidly about the shoulder at 3 rad/s */
    nlink_state_t s = {{0.0, 0.0, 0.0}, {3.0, 0.0, 0.0}};
    ck_assert_double_eq_tol(nlink_energy(&d, &s), 0.5 * second * 9.0 - 9.81 * first, 1e-12);
    /* horizontal to the right (V = 0); joint 3 spinning alone: link 3 and the tip mass
     * about joint 3 at 2 rad/s */
    nlink_state_t h = {{SCN_PI / 2, 0.0, 0.0}, {0.0, 0.0, 2.0}};
    const double j3 = 0.24 * 0.01 / 12.0 + 0.24 * 0.05 * 0.05 + 0.3 * 0.1 * 0.1;
    ck_assert_double_eq_tol(nlink_energy(&d, &h), 0.5 * j3 * 4.0, 1e-12);
}
END_TEST

START_TEST(test_holding_torques_by_hand)
{
    /* Straight to the right at rest: each joint holds the moment of everything
     * beyond it. Gravity turns the links clockwise, which is -theta_1 but
     * +theta_k for k >= 2 (theta2's sign), so tau_1 > 0 and tau_2, tau_3 < 0. */
    nlink_dyn_t d = dyn_of(1);
    const double joint_x[3] = {0.0, 0.23, 0.38};
    double tau[NLINK_MAX] = {0.0}, acc[NLINK_MAX];
    for (int j = 0; j < 3; j++) {
        double m = 0.0;
        for (int k = 0; k < 5; k++)
            if (three_mass_x[k][0] > joint_x[j] || (j == 0))
                m += three_mass_x[k][1] * (three_mass_x[k][0] - joint_x[j]);
        tau[j] = (j == 0 ? 1.0 : -1.0) * 9.81 * m;
    }
    nlink_state_t s = {{SCN_PI / 2, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    nlink_accel(&d, &s, tau, acc);
    for (int j = 0; j < 3; j++)
        ck_assert_double_eq_tol(acc[j], 0.0, 1e-11);
    /* without them it falls: link 1 turns clockwise */
    const double zero[NLINK_MAX] = {0.0};
    nlink_accel(&d, &s, zero, acc);
    ck_assert_double_lt(acc[0], -1.0);
}
END_TEST

START_TEST(test_pendulum_by_hand)
{
    /* one link: J thdd = tau - g S sin th */
    nlink_arm_t a;
    nlink_dyn_t d;
    memset(&a, 0, sizeof a);
    a.n = 1;
    a.g = 9.81;
    a.l[0] = 0.4;
    a.m[0] = 2.0;
    a.com[0] = 0.3;
    a.inertia[0] = 0.01;
    a.tau_max[0] = 1.0;
    a.n_points = 1;
    a.pt[0] = (nlink_point_t){0, 0.4, 0.5};
    ck_assert_int_eq(nlink_check(&a), 0);
    nlink_prepare(&a, &d);
    nlink_state_t s = {{1.0}, {5.0}};
    double tau[NLINK_MAX] = {3.0}, acc[NLINK_MAX];
    nlink_accel(&d, &s, tau, acc);
    const double j = 0.01 + 2.0 * 0.09 + 0.5 * 0.16, sm = 2.0 * 0.3 + 0.5 * 0.4;
    ck_assert_double_eq_tol(acc[0], (3.0 - 9.81 * sm * sin(1.0)) / j, 1e-12);
}
END_TEST

/* Lagrangian L = K - V from nlink_energy alone: V = E(th, 0), K = E - V. */
static double lagr(const nlink_dyn_t *d, const double th[NLINK_MAX], const double thd[NLINK_MAX])
{
    nlink_state_t s, r;
    memset(&s, 0, sizeof s);
    memcpy(s.th, th, sizeof s.th);
    memcpy(s.thd, thd, sizeof s.thd);
    r = s;
    memset(r.thd, 0, sizeof r.thd);
    return nlink_energy(d, &s) - 2.0 * nlink_energy(d, &r);
}

/* dL/dthd_i: L is quadratic in thd, so the central difference is exact. */
static double momentum(const nlink_dyn_t *d, const double th[NLINK_MAX],
                       const double thd[NLINK_MAX], int i)
{
    double a[NLINK_MAX], b[NLINK_MAX];
    memcpy(a, thd, sizeof a);
    memcpy(b, thd, sizeof b);
    a[i] += 1e-3;
    b[i] -= 1e-3;
    return (lagr(d, th, a) - lagr(d, th, b)) / 2e-3;
}

/* Residual of d/dt dL/dthd - dL/dth = tau along the computed accelerations, by
 * central differences of the energy: independent of nlink_accel's algebra. */
START_TEST(test_lagrange_from_energy)
{
    static const double states[3][9] = {
        {1.0, -0.5, 0.7, 0.7, -1.3, 2.0, 2.0, -1.0, 0.5},
        {4.0, 0.8, -2.0, -3.0, 2.5, 4.0, -5.0, 3.0, -1.0},
        {2.5, -2.0, 1.5, 6.0, -4.0, -8.0, 10.0, -4.0, 1.5},
    };
    nlink_dyn_t d = dyn_of(1);
    for (int c = 0; c < 3; c++) {
        nlink_state_t s;
        double tau[NLINK_MAX] = {0.0}, acc[NLINK_MAX];
        memset(&s, 0, sizeof s);
        for (int j = 0; j < 3; j++) {
            s.th[j] = states[c][j];
            s.thd[j] = states[c][3 + j];
            tau[j] = states[c][6 + j];
        }
        nlink_accel(&d, &s, tau, acc);
        const double e = 1e-5;
        for (int i = 0; i < 3; i++) {
            double thp[NLINK_MAX] = {0}, thm[NLINK_MAX] = {0}, vp[NLINK_MAX] = {0},
                   vm[NLINK_MAX] = {0};
            for (int j = 0; j < 3; j++) {
                thp[j] = s.th[j] + e * s.thd[j];
                thm[j] = s.th[j] - e * s.thd[j];
                vp[j] = s.thd[j] + e * acc[j];
                vm[j] = s.thd[j] - e * acc[j];
            }
            const double dpdt = (momentum(&d, thp, vp, i) - momentum(&d, thm, vm, i)) / (2 * e);
            double a[NLINK_MAX], b[NLINK_MAX];
            memcpy(a, s.th, sizeof a);
            memcpy(b, s.th, sizeof b);
            a[i] += e;
            b[i] -= e;
            const double dldth = (lagr(&d, a, s.thd) - lagr(&d, b, s.thd)) / (2 * e);
            ck_assert_double_eq_tol(dpdt - dldth, tau[i], 1e-5);
        }
    }
}
END_TEST

START_TEST(test_rest_equilibrium)
{
    nlink_dyn_t d = dyn_of(_i);
    nlink_state_t s;
    double zero[NLINK_MAX] = {0.0}, acc[NLINK_MAX] = {1.0, 1.0, 1.0, 1.0};
    memset(&s, 0, sizeof s);
    nlink_accel(&d, &s, zero, acc);
    for (int j = 0; j < d.n; j++)
        ck_assert(acc[j] == 0.0);
    /* and stable: a push stays small */
    s.th[0] = 0.05;
    for (int k = 0; k < 2000; k++)
        nlink_rk4(&d, &s, zero, 0.001);
    for (int j = 0; j < d.n; j++)
        ck_assert_double_lt(fabs(s.th[j]), 0.3);
}
END_TEST

/* Largest relative energy error over 2 s of zero-torque motion at step h. */
static double drift(const nlink_dyn_t *d, double h)
{
    nlink_state_t s = {{2.0, 0.5, -1.0}, {1.0, -2.0, 3.0}};
    const double zero[NLINK_MAX] = {0.0};
    const double e0 = nlink_energy(d, &s);
    double worst = 0.0;
    const int n = (int)(2.0 / h + 0.5);
    for (int k = 0; k < n; k++) {
        nlink_rk4(d, &s, zero, h);
        const double e = fabs(nlink_energy(d, &s) - e0);
        worst = e > worst ? e : worst;
    }
    return worst / fabs(e0);
}

START_TEST(test_energy_rk4_order)
{
    nlink_dyn_t d = dyn_of(1);
    const double a = drift(&d, 0.001), b = drift(&d, 0.0005);
    ck_assert_double_lt(b, 1e-7);
    /* fourth order: halving h divides the drift by about 16 */
    ck_assert_double_gt(a / b, 11.0);
    ck_assert_double_lt(a / b, 24.0);
}
END_TEST

/* ---- two links: the same arm as sim/arm.c's rigid model ----------------------- */
/* Not bit for bit (other algebra: absolute angles and Cholesky against Cramer in
 * relative angles): accelerations agree within 2e-15 relative (measured: 5e-16). */

static const double two_states[4][6] = {
    {1.0, -0.5, 0.7, -1.3, 2.0, -1.0},
    {4.0, 0.8, -3.0, 2.5, -5.0, 3.0},
    {2.5, -2.0, 6.0, -4.0, 10.0, -7.0},
    {3.164, -0.827, 12.0, -9.0, 20.0, 20.0},
};

START_TEST(test_two_links_match_rigid)
{
    nlink_dyn_t d = dyn_of(0);
    const double *x = two_states[_i];
    arm_state_t a = {{x[0], x[1]}, {x[2], x[3]}};
    nlink_state_t s = {{x[0], x[1]}, {x[2], x[3]}};
    double tau[NLINK_MAX] = {x[4], x[5]}, ref[2], acc[NLINK_MAX];
    arm_accel(ARM_MODEL_RIGID, &a, tau, ref);
    nlink_accel(&d, &s, tau, acc);
    for (int j = 0; j < 2; j++)
        ck_assert_double_eq_tol(acc[j], ref[j], 2e-15 * fabs(ref[j]));
    ck_assert_double_eq_tol(nlink_energy(&d, &s), arm_energy(ARM_MODEL_RIGID, &a), 1e-13);
    /* kinematics: elbow and tip */
    double elbow[2], tip[2], p[NLINK_MAX + 1][2];
    arm_fk(a.th, elbow, tip);
    nlink_fk(&d, s.th, p);
    for (int j = 0; j < 2; j++) {
        ck_assert_double_eq_tol(p[1][j], elbow[j], 1e-15);
        ck_assert_double_eq_tol(p[2][j], tip[j], 1e-15);
    }
    /* 0.2 s of RK4 substeps of 0.01 s under constant torques (over 1 s the fast
     * cases amplify the last-bit differences to 1e-7: the motion is chaotic) */
    for (int k = 0; k < 20; k++) {
        arm_rk4(ARM_MODEL_RIGID, &a, tau, 0.01);
        nlink_rk4(&d, &s, tau, 0.01);
    }
    for (int j = 0; j < 2; j++) {
        ck_assert_double_eq_tol(s.th[j], a.th[j], 1e-13 * (1.0 + fabs(a.th[j])));
        ck_assert_double_eq_tol(s.thd[j], a.thd[j], 1e-13 * (1.0 + fabs(a.thd[j])));
    }
}
END_TEST

START_TEST(test_check_refuses)
{
    nlink_arm_t a;
    nlink_three_arm(&a);
    a.n = NLINK_MAX + 1;
    ck_assert_int_eq(nlink_check(&a), -1);
    nlink_three_arm(&a);
    a.l[2] = 0.0;
    ck_assert_int_eq(nlink_check(&a), -1);
    nlink_three_arm(&a);
    a.pt[1].link = 3;
    ck_assert_int_eq(nlink_check(&a), -1);
    nlink_three_arm(&a);
    a.m[2] = a.inertia[2] = 0.0;
    a.n_points = 1; /* link 3 without the tip mass: no inertia about joint 3 */
    ck_assert_int_eq(nlink_check(&a), -1);
}
END_TEST

Suite *nlink_suite(void);

Suite *nlink_suite(void)
{
    Suite *su = suite_create("nlink");
    TCase *hand = tcase_create("by hand");
    tcase_add_test(hand, test_energy_by_hand);
    tcase_add_test(hand, test_holding_torques_by_hand);
    tcase_add_test(hand, test_pendulum_by_hand);
    tcase_add_test(hand, test_check_refuses);
    suite_add_tcase(su, hand);
    TCase *dyn = tcase_create("dynamics");
    tcase_add_test(dyn, test_lagrange_from_energy);
    tcase_add_loop_test(dyn, test_rest_equilibrium, 0, 2);
    tcase_add_test(dyn, test_energy_rk4_order);
    tcase_add_loop_test(dyn, test_two_links_match_rigid, 0, 4);
    suite_add_tcase(su, dyn);
    return su;
}
