/* check_arm.c - dynamics, RK4, kinematics and the event checks of arm_step. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "sim/arm.h"
#include "sim/trig.h"

/* ---- dynamics ---------------------------------------------------------------- */

/* Reference accelerations, computed with /usr/bin/python3 outside this code base:
 * the Euler-Lagrange equations of the printed K (paper: thd^T M thd with M of A.2;
 * rigid: K in phidot = th1dot - th2dot) and V, differentiated exactly with
 * hyper-dual numbers and solved for thdd; the hand-derived formulas of PAPER-NOTES
 * agree with them to 6e-16. State order: th1, th2, th1dot, th2dot, tau1, tau2. */
typedef struct {
    arm_model_t model;
    double x[6];
    double acc[2];
} acc_case_t;

static const acc_case_t acc_cases[] = {
    {ARM_MODEL_PAPER, {1.0, -0.5, 0.7, -1.3, 2.0, -1.0}, {-43.497824669148976, 40.635385664777225}},
    {ARM_MODEL_PAPER, {4.0, 0.8, -3.0, 2.5, -5.0, 3.0}, {-31.666258775163019, 109.62165958134133}},
    {ARM_MODEL_PAPER, {2.5, -2.0, 6.0, -4.0, 10.0, -7.0}, {48.958352585779728, -234.24454552897797}},
    {ARM_MODEL_RIGID, {1.0, -0.5, 0.7, -1.3, 2.0, -1.0}, {-35.596078702239396, -56.155299662196796}},
    {ARM_MODEL_RIGID, {4.0, 0.8, -3.0, 2.5, -5.0, 3.0}, {31.394159152032021, 135.13686087274786}},
    {ARM_MODEL_RIGID, {2.5, -2.0, 6.0, -4.0, 10.0, -7.0}, {54.309647221130859, -188.99331037018791}},
};

START_TEST(test_accel_reference)
{
    const acc_case_t *c = &acc_cases[_i];
    arm_state_t s = {{c->x[0], c->x[1]}, {c->x[2], c->x[3]}};
    double tau[2] = {c->x[4], c->x[5]}, acc[2];
    arm_accel(c->model, &s, tau, acc);
    for (int j = 0; j < 2; j++)
        ck_assert_double_eq_tol(acc[j], c->acc[j], 1e-12 * fabs(c->acc[j]));
}
END_TEST

START_TEST(test_rest_equilibrium)
{
    arm_state_t s = {{0.0, 0.0}, {0.0, 0.0}};
    double tau[2] = {0.0, 0.0}, acc[2] = {1.0, 1.0};
    arm_accel((arm_model_t)_i, &s, tau, acc);
    ck_assert(acc[0] == 0.0 && acc[1] == 0.0);
    /* and it is stable: a small push stays small (upright would fall away) */
    s.th[0] = 0.05;
    for (int k = 0; k < 1000; k++)
        arm_rk4((arm_model_t)_i, &s, tau, 0.001);
    ck_assert(fabs(s.th[0]) < 0.06 && fabs(s.th[1]) < 0.2);
}
END_TEST

/* Largest |E(t) - E(0)| / max(|E(0)|, 1 J) over 2 s of zero-torque motion. */
static double energy_drift(arm_model_t dyn, arm_model_t energy, double h)
{
    arm_state_t s = {{2.0, 0.5}, {1.0, -2.0}};
    const double tau[2] = {0.0, 0.0};
    double e0 = arm_energy(energy, &s), worst = 0.0;
    int n = (int)(2.0 / h + 0.5);
    for (int k = 0; k < n; k++) {
        arm_rk4(dyn, &s, tau, h);
        double d = fabs(arm_energy(energy, &s) - e0);
        worst = d > worst ? d : worst;
    }
    return worst / (fabs(e0) > 1.0 ? fabs(e0) : 1.0);
}

START_TEST(test_energy_conserved)
{
    ck_assert_double_lt(energy_drift(ARM_MODEL_PAPER, ARM_MODEL_PAPER, 1e-3), 1e-6);
    ck_assert_double_lt(energy_drift(ARM_MODEL_RIGID, ARM_MODEL_RIGID, 1e-3), 1e-6);
}
END_TEST

START_TEST(test_models_differ)
{
    /* the paper model has no centrifugal term in theta2: the physical energy drifts */
    ck_assert_double_gt(energy_drift(ARM_MODEL_PAPER, ARM_MODEL_RIGID, 1e-3), 1e-2);
    ck_assert_double_gt(energy_drift(ARM_MODEL_RIGID, ARM_MODEL_PAPER, 1e-3), 1e-2);
}
END_TEST

static arm_state_t integrate(arm_model_t model, double h, double t_end)
{
    arm_state_t s = {{2.0, 0.5}, {1.0, -2.0}};
    const double tau[2] = {1.5, -0.7};
    int n = (int)(t_end / h + 0.5);
    for (int k = 0; k < n; k++)
        arm_rk4(model, &s, tau, h);
    return s;
}

static double state_err(const arm_state_t *a, const arm_state_t *b)
{
    return fabs(a->th[0] - b->th[0]) + fabs(a->th[1] - b->th[1]) +
           fabs(a->thd[0] - b->thd[0]) + fabs(a->thd[1] - b->thd[1]);
}

/* Halving h divides the global error by 2^4: the observed order, against a
 * reference 16 times finer still, for h small enough to be asymptotic (at
 * h = 0.02 s the observed order is still 3.56 for the paper model). */
START_TEST(test_rk4_order)
{
    arm_model_t m = (arm_model_t)_i;
    arm_state_t ref = integrate(m, 0.4 / 25600.0, 0.4);
    arm_state_t a = integrate(m, 0.005, 0.4), b = integrate(m, 0.0025, 0.4);
    double order = log2(state_err(&a, &ref) / state_err(&b, &ref));
    ck_assert_double_ge(order, 3.7);
    ck_assert_double_le(order, 4.3);
}
END_TEST

/* ---- kinematics ---------------------------------------------------------------- */

static double dist_to(const double th[2], const double p[2])
{
    double elbow[2], tip[2];
    arm_fk(th, elbow, tip);
    return hypot(tip[0] - p[0], tip[1] - p[1]);
}

START_TEST(test_fk_frame)
{
    /* upright arm: elbow straight above the shoulder, tip above it */
    double th[2] = {3.14159265358979323846, 0.0}, elbow[2], tip[2];
    arm_fk(th, elbow, tip);
    ck_assert_double_eq_tol(elbow[0], 0.0, 1e-15);
    ck_assert_double_eq_tol(elbow[1], ARM_L1, 1e-15);
    ck_assert_double_eq_tol(tip[1], ARM_L1 + ARM_L2, 1e-15);
    /* theta2 > 0 turns link 2 clockwise (phi = th1 - th2): tip to the right */
    th[1] = 0.5;
    arm_fk(th, elbow, tip);
    ck_assert_double_eq_tol(tip[0], ARM_L2 * sin(0.5), 1e-15);
}
END_TEST

START_TEST(test_ik_destination)
{
    scenario_t s;
    double sol[2][2];
    scn_default(&s);
    ck_assert_int_eq(arm_ik(&s, s.dest, sol), 2);
    ck_assert_double_lt(sol[0][1], 0.0);
    for (int k = 0; k < 2; k++)
        ck_assert_double_lt(dist_to(sol[k], s.dest), 1e-9);
    /* PAPER-NOTES: about (3.164, -0.827) and (4.028, 0.827) */
    ck_assert_double_eq_tol(sol[0][0], 3.164, 1e-3);
    ck_assert_double_eq_tol(sol[0][1], -0.827, 1e-3);
    ck_assert_double_eq_tol(sol[1][0], 4.028, 1e-3);
    ck_assert_double_eq_tol(sol[1][1], 0.827, 1e-3);
    /* the paper's rounded pairs (Section 8.3) land within 1 cm of D */
    const double p1[2] = {3.14, -0.87}, p2[2] = {4.01, 0.79};
    ck_assert_double_lt(dist_to(p1, s.dest), 0.01);
    ck_assert_double_lt(dist_to(p2, s.dest), 0.01);
    const double far[2] = {0.5, 0.0};
    ck_assert_int_eq(arm_ik(&s, far, sol), -1);
}
END_TEST

START_TEST(test_at_dest_tolerance)
{
    scenario_t s;
    const double th[2] = {3.5, 0.4};
    double elbow[2], tip[2];
    scn_default(&s);
    arm_fk(th, elbow, tip);
    s.dest[0] = tip[0] + 0.029; /* tol = 0.03 */
    s.dest[1] = tip[1];
    ck_assert(arm_at_dest(&s, th));
    s.dest[0] = tip[0];
    s.dest[1] = tip[1] - 0.031;
    ck_assert(!arm_at_dest(&s, th));
}
END_TEST

/* ---- collisions ---------------------------------------------------------------- */

typedef struct {
    double th[2];
    rl_event_kind_t kind;
    int joint;
} col_case_t;

static const col_case_t col_cases[] = {
    {{4.85, 0.0}, RL_EV_OBSTACLE, 0},  /* elbow (-0.228, -0.031): link 1 in A */
    {{3.14159265358979, 0.5}, RL_EV_OBSTACLE, 1}, /* link 2 up-right into B */
    {{1.57079632679490, 0.0}, RL_EV_OBSTACLE, 1}, /* straight right: link 2 through C */
    {{3.164360, -0.826893}, RL_EV_NONE, 0},        /* an IK solution of D */
    {{3.14159265358979, 0.0}, RL_EV_NONE, 0},      /* upright */
    {{0.5, 2.5}, RL_EV_LIMIT, 0},                  /* both limits: joint 0 first */
    {{3.0, 2.5}, RL_EV_LIMIT, 1},                  /* theta2 > 3 pi / 4 */
    {{5.6, 0.0}, RL_EV_LIMIT, 0},                  /* theta1 > 7 pi / 4 */
};

START_TEST(test_collides)
{
    const col_case_t *c = &col_cases[_i];
    scenario_t s;
    rl_event_t ev;
    scn_default(&s);
    ck_assert_int_eq(arm_collides(&s, c->th, &ev), c->kind != RL_EV_NONE);
    ck_assert_int_eq(ev.kind, c->kind);
    if (c->kind != RL_EV_NONE)
        ck_assert_int_eq(ev.joint, c->joint);
}
END_TEST

START_TEST(test_touching_counts)
{
    /* link 1 horizontal to the left, link 2 up-left; A's top edge moved exactly onto
     * the elbow: touching is a collision */
    scenario_t s;
    rl_event_t ev;
    const double th[2] = {4.71238898038469, 1.0};
    double elbow[2], tip[2];
    scn_default(&s);
    arm_fk(th, elbow, tip);
    s.obs[0].y1 = elbow[1] - 1e-3;
    ck_assert(!arm_collides(&s, th, &ev));
    s.obs[0].y1 = elbow[1];
    ck_assert(arm_collides(&s, th, &ev));
    ck_assert_int_eq(ev.kind, RL_EV_OBSTACLE);
    ck_assert_int_eq(ev.joint, 0);
}
END_TEST

/* A straight arm (theta2 = 0) swinging up fast about the shoulder; one substep
 * per step so that substep ends are far apart. */
static void fast_swing(scenario_t *s, arm_state_t *st)
{
    scn_default(s);
    s->dt = 0.02;
    s->substep = 0.02;
    s->n_obstacles = 0;
    st->th[0] = 2.0;
    st->th[1] = 0.0;
    st->thd[0] = 30.0;
    st->thd[1] = 0.0;
}

/* A 2 cm square centred at radius r, angle a from the downward vertical. */
static scn_rect_t square_at(double r, double a, double half)
{
    double x = r * sin(a), y = -r * cos(a);
    scn_rect_t q = {x - half, y - half, x + half, y + half};
    return q;
}

START_TEST(test_tunnelling)
{
    scenario_t s;
    arm_state_t st, end;
    rl_event_t ev;
    const double tau[2] = {0.0, 0.0};
    fast_swing(&s, &st);
    s.obs[s.n_obstacles++] = square_at(0.40, 2.3, 0.01);
    /* neither end of the substep touches the thin obstacle ... */
    end = st;
    arm_rk4(s.model, &end, tau, s.substep);
    ck_assert_double_gt(end.th[0], 2.5);
    ck_assert(!arm_collides(&s, st.th, &ev));
    ck_assert(!arm_collides(&s, end.th, &ev));
    /* ... but the link sweeps through it in between */
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_OBSTACLE);
    ck_assert_int_eq(ev.joint, 1);
    ck_assert(!arm_collides(&s, st.th, &ev)); /* the last free configuration */
    ck_assert_double_gt(st.th[0], 2.2);
    ck_assert_double_lt(st.th[0], 2.3);
    ck_assert(ev.thd[0] > 25.0f);
    /* free_arm ignores it */
    fast_swing(&s, &st);
    s.obs[s.n_obstacles++] = square_at(0.40, 2.3, 0.01);
    arm_step(&s, &st, tau, 1, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_NONE);
    ck_assert(st.th[0] == end.th[0] && st.thd[0] == end.thd[0]);
}
END_TEST

START_TEST(test_first_event_in_time)
{
    scenario_t s;
    arm_state_t st;
    rl_event_t ev;
    const double tau[2] = {0.0, 0.0};
    arm_state_t end;
    fast_swing(&s, &st);
    end = st;
    arm_rk4(s.model, &end, tau, s.substep);
    /* link 2 meets P first; Q holds link 1 at the end of the step, and at one
     * configuration link 1 is tested first: only time order reports link 2 */
    s.obs[s.n_obstacles++] = square_at(0.40, 2.3, 0.01);
    s.obs[s.n_obstacles++] = square_at(0.15, end.th[0], 0.02);
    ck_assert(arm_collides(&s, end.th, &ev));
    ck_assert_int_eq(ev.joint, 0);
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_OBSTACLE);
    ck_assert_int_eq(ev.joint, 1);
    /* success before a collision: D on the tip's path before P */
    fast_swing(&s, &st);
    s.obs[s.n_obstacles++] = square_at(0.40, 2.4, 0.01);
    s.dest[0] = 0.47 * sin(2.2);
    s.dest[1] = -0.47 * cos(2.2);
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_SUCCESS);
    ck_assert(arm_at_dest(&s, st.th));
    ck_assert_double_lt(st.th[0], 2.2);
    ck_assert(ev.thd[0] == (float)st.thd[0] && ev.thd[1] == (float)st.thd[1]);
}
END_TEST

START_TEST(test_limit_event)
{
    scenario_t s;
    arm_state_t st = {{0.785398163397448 + 0.05, 0.0}, {-5.0, 0.0}};
    rl_event_t ev;
    const double tau[2] = {0.0, 0.0};
    scn_default(&s);
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_LIMIT);
    ck_assert_int_eq(ev.joint, 0);
    /* the last configuration before the limit, within one check of it */
    ck_assert_double_gt(st.th[0], s.th_min[0]);
    ck_assert_double_lt(st.th[0], s.th_min[0] + s.check_step / ARM_L1);
    /* the rates there: moving into the limit, as reward_schedule needs */
    ck_assert(ev.thd[0] == (float)st.thd[0]);
    ck_assert(ev.thd[0] < -4.0f);
}
END_TEST

START_TEST(test_step_saturates_and_is_deterministic)
{
    scenario_t s;
    rl_event_t ev;
    arm_state_t a = {{3.0, 0.3}, {0.0, 0.0}}, b = a, c = a;
    const double big[2] = {500.0, -500.0}, sat[2] = {20.0, -20.0};
    scn_default(&s);
    s.n_obstacles = 0;
    arm_step(&s, &a, big, 0, &ev);
    arm_step(&s, &b, sat, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_NONE);
    ck_assert(a.th[0] == b.th[0] && a.th[1] == b.th[1] && a.thd[0] == b.thd[0] &&
              a.thd[1] == b.thd[1]);
    /* no event: two substeps of arm_rk4, bit for bit */
    arm_rk4(s.model, &c, sat, s.substep);
    arm_rk4(s.model, &c, sat, s.substep);
    ck_assert(c.th[0] == b.th[0] && c.thd[1] == b.thd[1]);
    ck_assert(ev.thd[0] == (float)b.thd[0]);
}
END_TEST

/* arrive_speed: passing through D faster than the limit is no success (the trial
 * goes on); the same pass with no limit succeeds at once. */
START_TEST(test_arrive_speed)
{
    scenario_t s;
    double sol[2][2];
    scn_default(&s);
    ck_assert_int_eq(arm_ik(&s, s.dest, sol), 2);
    const double zero[2] = {0.0, 0.0};
    arm_state_t fast = {{sol[1][0], sol[1][1]}, {3.0, 0.0}}, fast2 = fast;
    rl_event_t ev;
    arm_step(&s, &fast, zero, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_SUCCESS);
    s.arrive_speed = 2.0;
    arm_step(&s, &fast2, zero, 0, &ev);
    ck_assert_int_ne(ev.kind, RL_EV_SUCCESS);
    arm_state_t slow = {{sol[1][0], sol[1][1]}, {0.1, 0.0}}; /* gravity adds < 1 rad/s */
    arm_step(&s, &slow, zero, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_SUCCESS);
    ck_assert_float_le(fabsf(ev.thd[0]) + fabsf(ev.thd[1]), 2.0f);
}
END_TEST

/* A NaN torque is no torque (never a NaN state); a NaN angle counts as a limit. */
START_TEST(test_nan_is_a_limit)
{
    scenario_t s;
    arm_state_t st = {{3.0, 0.3}, {0.0, 0.0}}, ref = st, bad = {{NAN, 0.3}, {0.0, 0.0}};
    rl_event_t ev, ev_ref;
    const double tau[2] = {NAN, 0.0}, zero[2] = {0.0, 0.0};
    scn_default(&s);
    arm_step(&s, &st, tau, 0, &ev);
    arm_step(&s, &ref, zero, 0, &ev_ref);
    ck_assert(memcmp(&st, &ref, sizeof st) == 0);
    ck_assert_int_eq(ev.kind, ev_ref.kind);
    ck_assert(arm_collides(&s, bad.th, &ev));
    ck_assert_int_eq(ev.kind, RL_EV_LIMIT);
}
END_TEST

/* arm_step's clearance map (arm.c) belongs to one geometry: after a step far from
 * every obstacle has marked the region clear, an obstacle moved onto the arm, or D
 * moved under the tip, is still found by the next step from the same state. */
START_TEST(test_step_sees_moved_geometry)
{
    scenario_t s;
    const arm_state_t start = {{3.0, -0.3}, {0.0, 0.0}};
    arm_state_t st = start;
    rl_event_t ev;
    const double tau[2] = {0.0, 0.0};
    double elbow[2], tip[2];
    scn_default(&s);
    arm_fk(start.th, elbow, tip);
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_NONE);
    /* a 2 cm square on the tip */
    const scn_rect_t on_tip = {tip[0] - 0.01, tip[1] - 0.01, tip[0] + 0.01, tip[1] + 0.01};
    s.obs[0] = on_tip;
    st = start;
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_OBSTACLE);
    ck_assert_int_eq(ev.joint, 1);
    /* the default again, then D on the tip */
    scn_default(&s);
    st = start;
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_NONE);
    s.dest[0] = tip[0];
    s.dest[1] = tip[1];
    st = start;
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_SUCCESS);
}
END_TEST

/* ---- trig ------------------------------------------------------------------------- */

/* |got - want| in units of want's last place. */
static double ulps(double got, double want)
{
    const double a = fabs(want);
    return fabs(got - want) / (nextafter(a, INFINITY) - a);
}

/* trig_sincos within 2 ulp of libm's sin and cos over the arm's angles and beyond
 * (libm's own error is below 1 ulp), and its kernel alone on [-pi/4, pi/4]. */
START_TEST(test_trig_accuracy)
{
    double worst = 0.0;
    for (int i = -80000; i <= 80000; i++) {
        const double x = i * 1e-4 + 3e-9;
        double s, c;
        trig_sincos(x, &s, &c);
        worst = fmax(worst, fmax(ulps(s, sin(x)), ulps(c, cos(x))));
    }
    for (int i = -7850; i <= 7850; i++) {
        const double y = i * 1e-4;
        double s, c;
        trig_kernel(y, &s, &c);
        worst = fmax(worst, fmax(ulps(s, sin(y)), ulps(c, cos(y))));
    }
    ck_assert_double_le(worst, 2.0);
}
END_TEST

Suite *arm_suite(void);

Suite *arm_suite(void)
{
    Suite *su = suite_create("arm");
    TCase *dyn = tcase_create("dynamics");
    tcase_add_loop_test(dyn, test_accel_reference, 0,
                        (int)(sizeof acc_cases / sizeof acc_cases[0]));
    tcase_add_loop_test(dyn, test_rest_equilibrium, 0, 2);
    tcase_add_test(dyn, test_energy_conserved);
    tcase_add_test(dyn, test_models_differ);
    tcase_add_loop_test(dyn, test_rk4_order, 0, 2);
    tcase_add_test(dyn, test_trig_accuracy);
    suite_add_tcase(su, dyn);
    TCase *kin = tcase_create("kinematics");
    tcase_add_test(kin, test_fk_frame);
    tcase_add_test(kin, test_ik_destination);
    tcase_add_test(kin, test_at_dest_tolerance);
    suite_add_tcase(su, kin);
    TCase *col = tcase_create("collisions");
    tcase_add_loop_test(col, test_collides, 0, (int)(sizeof col_cases / sizeof col_cases[0]));
    tcase_add_test(col, test_touching_counts);
    tcase_add_test(col, test_tunnelling);
    tcase_add_test(col, test_first_event_in_time);
    tcase_add_test(col, test_limit_event);
    tcase_add_test(col, test_step_saturates_and_is_deterministic);
    tcase_add_test(col, test_nan_is_a_limit);
    tcase_add_test(col, test_arrive_speed);
    tcase_add_test(col, test_step_sees_moved_geometry);
    suite_add_tcase(su, col);
    return su;
}
