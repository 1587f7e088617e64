/* check_prng.c - PCG32 reference vectors, the logarithm, the Gaussian. */
#include <check.h>
#include <float.h>
#include <math.h>

#include "rlarm_prng.h"

/* pcg32-demo's output for pcg32_srandom_r(&rng, 42, 54). */
START_TEST(pcg32_reference)
{
    static const uint32_t expect[6] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u,
                                       0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
    prng_t g;
    prng_seed(&g, 42u, 54u);
    for (int i = 0; i < 6; i++)
        ck_assert_uint_eq(prng_u32(&g), expect[i]);
}
END_TEST

START_TEST(uniform_range)
{
    prng_t g;
    prng_seed(&g, 1u, 2u);
    double sum = 0;
    for (int i = 0; i < 100000; i++) {
        const float u = prng_uniform(&g);
        ck_assert(u >= 0.0f && u < 1.0f);
        sum += (double)u;
    }
    ck_assert_double_eq_tol(sum / 100000, 0.5, 0.005);
}
END_TEST

/* prng_logf against the double-precision log, across normal and subnormal floats. */
START_TEST(logf_accuracy)
{
    const float xs[] = {1.0f, 2.0f, 0.5f, 1.41421f, 1.41422f, 0.70710f, 3.0f, 1e-3f,
                        1e-30f, 1e30f, FLT_MIN, 1e-40f, 1.4e-45f, FLT_MAX, 0.999999f};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        const double ref = log((double)xs[i]);
        const double got = (double)prng_logf(xs[i]);
        ck_assert_double_eq_tol(got, ref, 4e-7 * fmax(1.0, fabs(ref)));
    }
    for (float x = 1e-6f; x < 1.0f; x *= 1.37f) {
        const double ref = log((double)x);
        ck_assert_double_eq_tol((double)prng_logf(x), ref, 4e-7 * fmax(1.0, fabs(ref)));
    }
}
END_TEST

/* Moments of N(0, 1) over 200,000 draws: the sample mean has sd 0.0022, the variance 0.0032. */
START_TEST(gauss_moments)
{
    prng_t g;
    prng_seed(&g, 7u, 54u);
    double s = 0, s2 = 0, s4 = 0;
    const int n = 200000;
    for (int i = 0; i < n; i++) {
        const double z = (double)prng_gauss(&g);
        ck_assert(isfinite(z));
        s += z;
        s2 += z * z;
        s4 += z * z * z * z;
    }
    ck_assert_double_eq_tol(s / n, 0.0, 0.012);
    ck_assert_double_eq_tol(s2 / n, 1.0, 0.015);
    ck_assert_double_eq_tol(s4 / n, 3.0, 0.08); /* kurtosis of a normal */
}
END_TEST

/* The same seed gives the same stream, the Gaussian's cached spare included. */
START_TEST(reproducible)
{
    prng_t a, b;
    prng_seed(&a, 123u, 54u);
    prng_seed(&b, 123u, 54u);
    for (int i = 0; i < 1000; i++)
        ck_assert_float_eq(prng_gauss(&a), prng_gauss(&b));
    prng_t c = a; /* a copy is a checkpoint */
    for (int i = 0; i < 11; i++)
        ck_assert_float_eq(prng_gauss(&a), prng_gauss(&c));
    prng_seed(&b, 124u, 54u);
    ck_assert_uint_ne(prng_u32(&a), prng_u32(&b));
}
END_TEST

Suite *prng_suite(void)
{
    Suite *s = suite_create("prng");
    TCase *c = tcase_create("core");
    tcase_add_test(c, pcg32_reference);
    tcase_add_test(c, uniform_range);
    tcase_add_test(c, logf_accuracy);
    tcase_add_test(c, gauss_moments);
    tcase_add_test(c, reproducible);
    suite_add_tcase(s, c);
    return s;
}
