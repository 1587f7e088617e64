/* check_learner.c - eligibilities, TD error, traces, bounds and start values. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "rlarm_cmac.h"
#include "rlarm_learner.h"

#define CELLS 64u
static float w[CELLS * RLARM_FUNCS];
static learner_t l;
static learner_params_t p;

static void setup(void)
{
    learner_default_params(&p);
    ck_assert_int_eq(learner_init(&l, &p, w, CELLS, 1), LEARNER_OK);
}

/* No weight may be NaN or leave its bounds after any test. */
static void teardown(void)
{
    for (uint32_t c = 0; c < CELLS; c++) {
        for (int f = 0; f < RLARM_FUNCS; f++)
            ck_assert_float_finite(w[c * RLARM_FUNCS + f]);
        for (int j = 0; j < RLARM_JOINTS; j++) {
            ck_assert_float_le(fabsf(w[c * RLARM_FUNCS + RLARM_F_MU(j)]), l.hi[j]);
            ck_assert_float_ge(w[c * RLARM_FUNCS + RLARM_F_SIGMA(j)], l.lo[RLARM_JOINTS + j]);
        }
    }
}

static double log_gauss(double tau, double mu, double sigma)
{
    return -0.5 * log(2.0 * 3.14159265358979323846) - log(sigma) -
           (tau - mu) * (tau - mu) / (2.0 * sigma * sigma);
}

/* eq. 9's derivatives against central differences of ln g, in double. */
START_TEST(eligibility_matches_finite_differences)
{
    const double cases[][3] = {{1.0, 0.0, 10.0}, {-3.0, 2.0, 1.5}, {7.5, 7.0, 0.5},
                               {-19.0, 5.0, 4.0}, {0.2, -0.1, 2.5}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const double tau = cases[i][0], mu = cases[i][1], sigma = cases[i][2], h = 1e-5;
        float out[RLARM_FUNCS] = {0};
        out[RLARM_F_MU(0)] = (float)mu;
        out[RLARM_F_SIGMA(0)] = (float)sigma;
        out[RLARM_F_MU(1)] = (float)mu;
        out[RLARM_F_SIGMA(1)] = (float)sigma;
        const float t[RLARM_JOINTS] = {(float)tau, (float)tau};
        float e[2 * RLARM_JOINTS];
        learner_eligibility(out, t, e);
        const double dmu = (log_gauss(tau, mu + h, sigma) - log_gauss(tau, mu - h, sigma)) / (2 * h);
        const double dsig = (log_gauss(tau, mu, sigma + h) - log_gauss(tau, mu, sigma - h)) / (2 * h);
        ck_assert_double_eq_tol((double)e[0], dmu, 1e-4 * fmax(1.0, fabs(dmu)));
        ck_assert_double_eq_tol((double)e[RLARM_JOINTS], dsig, 1e-4 * fmax(1.0, fabs(dsig)));
        ck_assert_float_eq(e[1], e[0]);
    }
}
END_TEST

START_TEST(start_values)
{
    for (uint32_t c = 0; c < CELLS; c++) {
        const uint32_t t[RLARM_CMAC_K] = {c, c, c, c};
        float out[RLARM_FUNCS];
        cmac_read(w, t, out);
        /* four times the same cell: 4 x sigma_init / 4 */
        ck_assert_float_eq(out[RLARM_F_V], 0.0f);
        ck_assert_float_eq(out[RLARM_F_MU(0)], 0.0f);
        ck_assert_float_eq_tol(out[RLARM_F_SIGMA(1)], 10.0f, 1e-6f);
    }
}
END_TEST

START_TEST(td_error)
{
    /* eq. 5: r + gamma V(x') - V(x); terminal: V(x') = 0 */
    ck_assert_float_eq_tol(learner_td_error(&l, 1.0f, 2.0f, 4.0f, 0), 1.0f + 0.95f * 4.0f - 2.0f, 1e-6f);
    ck_assert_float_eq_tol(learner_td_error(&l, 60.0f, 2.0f, 4.0f, 1), 58.0f, 1e-6f);
}
END_TEST

/* Disjoint tiles per visit; eps = 1 every step. The visit queued first gets
 * alpha/K * lambda^j at update j, for j < queue_len, then nothing more (eq. 6 with
 * the queue of Section 8.1). */
START_TEST(trace_decay)
{
    const float e[2 * RLARM_JOINTS] = {0.5f, -0.25f, 0.0f, 0.0f};
    double expect = 0.0;
    for (uint32_t step = 0; step < 8; step++) {
        const uint32_t t[RLARM_CMAC_K] = {4 * step, 4 * step + 1, 4 * step + 2, 4 * step + 3};
        learner_update(&l, t, e, 1.0f);
        if (step < p.queue_len)
            expect += 0.1 / 4.0 * pow(0.5, (double)step);
        ck_assert_double_eq_tol((double)w[0 * RLARM_FUNCS + RLARM_F_V], expect, 1e-7);
        /* mu_1 follows beta * eps * lambda^j * e_mu / K */
        ck_assert_double_eq_tol((double)w[1 * RLARM_FUNCS + RLARM_F_MU(0)], 0.5 * expect, 1e-7);
        ck_assert_double_eq_tol((double)w[2 * RLARM_FUNCS + RLARM_F_MU(1)], -0.25 * expect, 1e-7);
    }
    /* the newest visit got exactly one update */
    ck_assert_float_eq_tol(w[28 * RLARM_FUNCS + RLARM_F_V], 0.025f, 1e-7f);
    learner_reset(&l);
    ck_assert_uint_eq(l.count, 0u);
}
END_TEST

/* A state visited twice within the queue accumulates both traces: 1 + lambda. */
START_TEST(accumulating_trace)
{
    const float e[2 * RLARM_JOINTS] = {0};
    const uint32_t t[RLARM_CMAC_K] = {5, 6, 7, 8};
    learner_update(&l, t, e, 0.0f);
    learner_update(&l, t, e, 2.0f);
    /* second update: visit 0 (trace 1) and visit 1 (trace lambda), same cells */
    ck_assert_float_eq_tol(w[5 * RLARM_FUNCS + RLARM_F_V], 0.1f * 2.0f * 1.5f / 4.0f, 1e-6f);
}
END_TEST

/* Huge TD errors push mu and sigma to their bounds and no further. */
START_TEST(bounds_hold)
{
    const float e[2 * RLARM_JOINTS] = {1e3f, -1e3f, 1e3f, -1e3f};
    const uint32_t t[RLARM_CMAC_K] = {1, 2, 3, 4};
    for (int i = 0; i < 10; i++)
        learner_update(&l, t, e, 1e4f);
    float out[RLARM_FUNCS];
    cmac_read(w, t, out);
    ck_assert_float_eq_tol(out[RLARM_F_MU(0)], 20.0f, 1e-4f);
    ck_assert_float_eq_tol(out[RLARM_F_MU(1)], -20.0f, 1e-4f);
    ck_assert_float_eq_tol(out[RLARM_F_SIGMA(0)], 10.0f, 1e-4f);
    ck_assert_float_eq_tol(out[RLARM_F_SIGMA(1)], 0.5f, 1e-4f);
}
END_TEST

/* Each joint has its own bounds, start sigma and step: joint 1 here has the
 * three-link elbow's 5 Nm scale (a quarter of joint 0's), worked out by hand. */
START_TEST(per_joint_bounds)
{
    learner_params_t b = p;
    b.mu_max[1] = 5.0f;
    b.sigma_min[1] = 0.125f;
    b.sigma_max[1] = 2.5f;
    b.sigma_init[1] = 2.0f;
    b.beta[1] = 0.025f;
    ck_assert_int_eq(learner_init(&l, &b, w, CELLS, 1), LEARNER_OK);
    const uint32_t t[RLARM_CMAC_K] = {1, 2, 3, 4};
    float out[RLARM_FUNCS];
    cmac_read(w, t, out);
    ck_assert_float_eq(out[RLARM_F_SIGMA(0)], 10.0f); /* 4 x 2.5 */
    ck_assert_float_eq(out[RLARM_F_SIGMA(1)], 2.0f);  /* 4 x 0.5 */
    /* one small step: weight += beta_j * eps * e / K, below every bound */
    const float e[2 * RLARM_JOINTS] = {4.0f, 4.0f, -4.0f, -4.0f};
    learner_update(&l, t, e, 1.0f);
    ck_assert_float_eq_tol(w[1 * RLARM_FUNCS + RLARM_F_MU(0)], 0.1f, 1e-7f);
    ck_assert_float_eq_tol(w[1 * RLARM_FUNCS + RLARM_F_MU(1)], 0.025f, 1e-7f);
    ck_assert_float_eq_tol(w[1 * RLARM_FUNCS + RLARM_F_SIGMA(0)], 2.4f, 1e-6f);
    ck_assert_float_eq_tol(w[1 * RLARM_FUNCS + RLARM_F_SIGMA(1)], 0.475f, 1e-7f);
    /* huge steps up: each weight stops at its own joint's bound / K (a fresh
     * queue: the small step's visit would pull sigma back down) */
    learner_reset(&l);
    const float up[2 * RLARM_JOINTS] = {1e3f, 1e3f, 1e3f, 1e3f};
    for (int i = 0; i < 3; i++)
        learner_update(&l, t, up, 1e4f);
    ck_assert_float_eq(w[2 * RLARM_FUNCS + RLARM_F_MU(0)], 5.0f);     /* 20 / 4 */
    ck_assert_float_eq(w[2 * RLARM_FUNCS + RLARM_F_MU(1)], 1.25f);    /* 5 / 4 */
    ck_assert_float_eq(w[2 * RLARM_FUNCS + RLARM_F_SIGMA(0)], 2.5f);  /* 10 / 4 */
    ck_assert_float_eq(w[2 * RLARM_FUNCS + RLARM_F_SIGMA(1)], 0.625f); /* 2.5 / 4 */
    /* and down */
    learner_reset(&l);
    const float down[2 * RLARM_JOINTS] = {-1e3f, -1e3f, -1e3f, -1e3f};
    for (int i = 0; i < 3; i++)
        learner_update(&l, t, down, 1e4f);
    cmac_read(w, t, out);
    ck_assert_float_eq(out[RLARM_F_MU(0)], -20.0f);
    ck_assert_float_eq(out[RLARM_F_MU(1)], -5.0f);
    ck_assert_float_eq(out[RLARM_F_SIGMA(0)], 0.5f);
    ck_assert_float_eq(out[RLARM_F_SIGMA(1)], 0.125f);
}
END_TEST

START_TEST(params_checked)
{
    learner_params_t b = p;
    b.gamma = 1.5f;
    ck_assert_int_eq(learner_params_check(&b), LEARNER_E_GAMMA);
    b = p;
    b.queue_len = 0;
    ck_assert_int_eq(learner_params_check(&b), LEARNER_E_QUEUE);
    b = p;
    b.sigma_min[0] = 20.0f;
    ck_assert_int_eq(learner_params_check(&b), LEARNER_E_SIGMA);
    b = p;
    b.sigma_init[1] = 0.25f; /* below joint 1's sigma_min only */
    ck_assert_int_eq(learner_params_check(&b), LEARNER_E_SIGMA);
    b = p;
    b.sigma_min[1] = 0.0f;
    ck_assert_int_eq(learner_params_check(&b), LEARNER_E_SIGMA);
    b = p;
    b.alpha = NAN;
    ck_assert_int_eq(learner_params_check(&b), LEARNER_E_RATE);
    b = p;
    b.beta[1] = 1.5f;
    ck_assert_int_eq(learner_params_check(&b), LEARNER_E_RATE);
    b = p;
    b.mu_max[1] = 0.0f;
    ck_assert_int_eq(learner_params_check(&b), LEARNER_E_MU);
    ck_assert_int_eq(learner_init(&l, &b, w, CELLS, 0), LEARNER_E_MU);
    b = p;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        b.mu_max[j] = INFINITY;
        b.sigma_min[j] = -INFINITY;
        b.sigma_max[j] = INFINITY;
    }
    ck_assert_int_eq(learner_params_check(&b), LEARNER_OK); /* the literal paper */
}
END_TEST

/* The sampled torques follow N(mu, sigma) with the eligibilities of what was drawn. */
START_TEST(act_samples_gaussian)
{
    float out[RLARM_FUNCS] = {0};
    out[RLARM_F_MU(0)] = 3.0f;
    out[RLARM_F_SIGMA(0)] = 2.0f;
    out[RLARM_F_MU(1)] = -1.0f;
    out[RLARM_F_SIGMA(1)] = 0.5f;
    prng_t g;
    prng_seed(&g, 5, 54);
    double s0 = 0, s00 = 0, s1 = 0;
    const int n = 100000;
    for (int i = 0; i < n; i++) {
        float tau[RLARM_JOINTS], e[2 * RLARM_JOINTS], e2[2 * RLARM_JOINTS];
        learner_act(out, &g, tau, e);
        learner_eligibility(out, tau, e2);
        ck_assert_mem_eq(e, e2, sizeof e);
        s0 += (double)tau[0];
        s00 += (double)tau[0] * (double)tau[0];
        s1 += (double)tau[1];
    }
    const double m0 = s0 / n, v0 = s00 / n - m0 * m0;
    ck_assert_double_eq_tol(m0, 3.0, 0.03);
    ck_assert_double_eq_tol(sqrt(v0), 2.0, 0.03);
    ck_assert_double_eq_tol(s1 / n, -1.0, 0.01);
}
END_TEST

Suite *learner_suite(void)
{
    Suite *s = suite_create("learner");
    TCase *c = tcase_create("core");
    tcase_add_checked_fixture(c, setup, teardown);
    tcase_add_test(c, eligibility_matches_finite_differences);
    tcase_add_test(c, start_values);
    tcase_add_test(c, td_error);
    tcase_add_test(c, trace_decay);
    tcase_add_test(c, accumulating_trace);
    tcase_add_test(c, bounds_hold);
    tcase_add_test(c, per_joint_bounds);
    tcase_add_test(c, params_checked);
    tcase_add_test(c, act_samples_gaussian);
    suite_add_tcase(s, c);
    return s;
}
