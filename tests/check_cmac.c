/* check_cmac.c - CMAC layout, quantization, indexing, hashing, read and update. */
#include <check.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "rlarm_cmac.h"
#include "learn/train.h"

static scenario_t scn;
static preset_t case1, case2;
static float w[RLARM_CMAC_CAPACITY * RLARM_FUNCS];

static void setup(void)
{
    scn_default(&scn);
    ck_assert_int_eq(preset_get("case1", &scn, 0, &case1), 0);
    ck_assert_int_eq(preset_get("case2", &scn, 0, &case2), 0);
    memset(w, 0, sizeof w);
}

/* Section 4.2: K Q^N = 4 * 6^4 and K Qp^2 Qv^2 = 4 * 12^2 * 6^2. */
START_TEST(weight_counts)
{
    ck_assert_uint_eq(case1.layout.size, 5184u);
    ck_assert_uint_eq(case2.layout.size, 20736u);
    ck_assert_uint_eq(case1.layout.hashed, 0u);
    ck_assert_uint_eq(case2.layout.hashed, 0u);
    ck_assert_uint_eq(cmac_weights(&case2.layout), 20736u * 5u);
}
END_TEST

static int shared_tiles(const cmac_layout_t *L, const float *xa, const float *xb)
{
    uint32_t ta[RLARM_CMAC_K], tb[RLARM_CMAC_K];
    cmac_tiles(L, xa, ta);
    cmac_tiles(L, xb, tb);
    int n = 0;
    for (int k = 0; k < RLARM_CMAC_K; k++)
        n += ta[k] == tb[k];
    return n;
}

/* Figure 3: with Q = 6, K = 4 over the joint ranges, x_A = [3.14, 0.00] and
 * x_B = [3.44, 0.20] share 3 of 4 tiles, and updating p_A moves p_B by 3/4. */
START_TEST(figure3_generalization)
{
    const float xa[4] = {3.14f, 0.0f, 0.00f, 0.0f}, xb[4] = {3.44f, 0.0f, 0.20f, 0.0f};
    const cmac_layout_t *L = &case1.layout;
    ck_assert_int_eq(shared_tiles(L, xa, xb), 3);
    uint32_t ta[RLARM_CMAC_K], tb[RLARM_CMAC_K];
    float pa[RLARM_FUNCS], pb[RLARM_FUNCS];
    cmac_tiles(L, xa, ta);
    cmac_tiles(L, xb, tb);
    cmac_add(w, ta, RLARM_F_V, 8.0f); /* p_A* - p_A = 8 */
    cmac_read(w, ta, pa);
    cmac_read(w, tb, pb);
    ck_assert_float_eq_tol(pa[RLARM_F_V], 8.0f, 1e-6f);
    ck_assert_float_eq_tol(pb[RLARM_F_V], 6.0f, 1e-6f);
    ck_assert_float_eq(pb[RLARM_F_MU(0)], 0.0f); /* other functions untouched */
}
END_TEST

/* A point far away shares nothing; a point within one resolution element of
 * another along one input shares at least K-1. */
START_TEST(locality)
{
    const float a[4] = {2.0f, 1.0f, 0.5f, -1.0f}, far[4] = {4.0f, 1.0f, 0.5f, -1.0f};
    ck_assert_int_eq(shared_tiles(&case2.layout, a, far), 0);
    const float near[4] = {2.1f, 1.0f, 0.5f, -1.0f};
    ck_assert_int_ge(shared_tiles(&case2.layout, a, near), RLARM_CMAC_K - 1);
}
END_TEST

/* Hand-computed cells of one state in Case 1 (see the quantization in rlarm_cmac.h):
 * fine cells (1, 12, 4, 14); elements per tiling k: th1 (0,0,0,1), th1dot 3,
 * th2 1, th2dot (3,3,4,4); strides 1, 6, 36, 216; 1296 cells per tiling. */
START_TEST(direct_index_by_hand)
{
    const float x[4] = {(float)(3.14159265358979323846 / 4 + 0.3), 0.0f, (float)(-3 * 3.14159265358979323846 / 4 + 1.1), 2.5f};
    uint32_t t[RLARM_CMAC_K];
    cmac_tiles(&case1.layout, x, t);
    ck_assert_uint_eq(t[0], 702u);
    ck_assert_uint_eq(t[1], 1296u + 702u);
    ck_assert_uint_eq(t[2], 2u * 1296u + 918u);
    ck_assert_uint_eq(t[3], 3u * 1296u + 919u);
}
END_TEST

/* The update "add (p* - p)/|A*| to each weight" reaches p* exactly where the tiles
 * are not shared with anything else. */
START_TEST(update_rule)
{
    const float x[4] = {3.0f, 2.0f, -1.0f, 0.5f};
    uint32_t t[RLARM_CMAC_K];
    float p[RLARM_FUNCS];
    cmac_tiles(&case2.layout, x, t);
    cmac_add(w, t, RLARM_F_MU(1), 3.0f);
    cmac_read(w, t, p);
    ck_assert_float_eq_tol(p[RLARM_F_MU(1)], 3.0f, 1e-6f);
    const float target = -1.5f;
    cmac_add(w, t, RLARM_F_MU(1), target - p[RLARM_F_MU(1)]);
    cmac_read(w, t, p);
    ck_assert_float_eq_tol(p[RLARM_F_MU(1)], target, 1e-6f);
    for (int k = 0; k < RLARM_CMAC_K; k++)
        ck_assert_float_eq_tol(w[t[k] * RLARM_FUNCS + RLARM_F_MU(1)], target / 4, 1e-6f);
}
END_TEST

static const float extremes[] = {0.0f, -0.0f, 1e-45f, -1e-45f, FLT_MIN, 1e30f, -1e30f,
                                 FLT_MAX, -FLT_MAX, 12.0f, -12.0f, 5.5f, 0.785f};

static void check_in_range(const cmac_layout_t *L, const float x[4])
{
    uint32_t t[RLARM_CMAC_K];
    cmac_tiles(L, x, t);
    for (int k = 0; k < RLARM_CMAC_K; k++)
        ck_assert_uint_lt(t[k], L->size);
}

/* Every input, finite or not, selects cells inside the table; direct and hashed. */
START_TEST(indices_in_table)
{
    const float special[] = {NAN, INFINITY, -INFINITY};
    cmac_layout_t hashed;
    ck_assert_int_eq(cmac_layout_init(&hashed, case2.layout.lo, case2.layout.width,
                                      case2.layout.q, 4096u),
                     CMAC_OK);
    ck_assert_uint_eq(hashed.hashed, 1u);
    const cmac_layout_t *layouts[3] = {&case1.layout, &case2.layout, &hashed};
    prng_t g;
    prng_seed(&g, 9, 1);
    for (int l = 0; l < 3; l++) {
        for (int n = 0; n < 20000; n++) {
            float x[4];
            for (int i = 0; i < 4; i++)
                x[i] = 60.0f * prng_uniform(&g) - 30.0f;
            check_in_range(layouts[l], x);
        }
        for (size_t a = 0; a < sizeof extremes / sizeof extremes[0]; a++)
            for (int s = 0; s < 3; s++) {
                const float x[4] = {extremes[a], special[s], -extremes[a], extremes[a]};
                const float y[4] = {special[s], extremes[a], special[s], special[s]};
                check_in_range(layouts[l], x);
                check_in_range(layouts[l], y);
            }
    }
}
END_TEST

/* NaN and -inf clamp to the first fine cell, +inf and huge values to the last. */
START_TEST(clamping)
{
    uint32_t a[RLARM_CMAC_K], b[RLARM_CMAC_K];
    const float lo[4] = {-100.0f, -100.0f, -100.0f, -100.0f};
    const float nan4[4] = {NAN, NAN, NAN, NAN};
    cmac_tiles(&case2.layout, lo, a);
    cmac_tiles(&case2.layout, nan4, b);
    ck_assert_mem_eq(a, b, sizeof a);
    const float hi[4] = {1e9f, 1e9f, 1e9f, 1e9f}, inf4[4] = {INFINITY, INFINITY, INFINITY,
                                                                INFINITY};
    cmac_tiles(&case2.layout, hi, a);
    cmac_tiles(&case2.layout, inf4, b);
    ck_assert_mem_eq(a, b, sizeof a);
    /* the last element of every tiling: q - 1 in each input */
    for (int k = 0; k < RLARM_CMAC_K; k++)
        ck_assert_uint_eq(a[k], (uint32_t)k * case2.layout.cells + case2.layout.cells - 1u);
}
END_TEST

/* Test vectors computed independently (Python) from the documented hash. */
START_TEST(hash_vectors)
{
    const uint32_t e0[4] = {0, 0, 0, 0}, e1[4] = {2, 3, 4, 5}, e2[4] = {11, 5, 11, 5},
                   e3[4] = {65535, 0, 1, 7};
    ck_assert_uint_eq(cmac_hash(0, e0), 0xc8fced69u);
    ck_assert_uint_eq(cmac_hash(1, e1), 0xcb0b8497u);
    ck_assert_uint_eq(cmac_hash(3, e2), 0x6a399853u);
    ck_assert_uint_eq(cmac_hash(2, e3), 0x8a5be27fu);
}
END_TEST

/* Hashing spreads the Case 2 cells over a small table: with 20,736 cells into 4,096,
 * every slot is used and none far more than the mean of about 5. */
START_TEST(hash_spread)
{
    static unsigned count[4096];
    memset(count, 0, sizeof count);
    uint32_t e[4];
    for (e[0] = 0; e[0] < 12; e[0]++)
        for (e[1] = 0; e[1] < 6; e[1]++)
            for (e[2] = 0; e[2] < 12; e[2]++)
                for (e[3] = 0; e[3] < 6; e[3]++)
                    for (uint32_t k = 0; k < 4; k++)
                        count[cmac_hash(k, e) & 4095u]++;
    unsigned max = 0, empty = 0;
    for (int i = 0; i < 4096; i++) {
        max = count[i] > max ? count[i] : max;
        empty += count[i] == 0;
    }
    ck_assert_uint_le(empty, 40u); /* Poisson(5.06): e^-5.06 * 4096 = 26 expected */
    ck_assert_uint_le(max, 18u);
}
END_TEST

START_TEST(layout_errors)
{
    cmac_layout_t L;
    const float lo[4] = {0, 0, 0, 0}, width[4] = {1, 1, 1, 1}, bad_w[4] = {1, 0, 1, 1},
                nan_w[4] = {1, 1, NAN, 1};
    const uint32_t q[4] = {6, 6, 6, 6}, q0[4] = {6, 0, 6, 6};
    ck_assert_int_eq(cmac_layout_init(&L, lo, width, q, 5184u), CMAC_OK);
    ck_assert_int_eq(cmac_layout_init(&L, lo, width, q0, 5184u), CMAC_E_Q);
    ck_assert_int_eq(cmac_layout_init(&L, lo, bad_w, q, 5184u), CMAC_E_WIDTH);
    ck_assert_int_eq(cmac_layout_init(&L, lo, nan_w, q, 5184u), CMAC_E_WIDTH);
    ck_assert_int_eq(cmac_layout_init(&L, lo, width, q, 0u), CMAC_E_SIZE);
    ck_assert_int_eq(cmac_layout_init(&L, lo, width, q, 5000u), CMAC_E_SIZE); /* hashed, not 2^n */
    ck_assert_int_eq(cmac_layout_init(&L, lo, width, q, RLARM_CMAC_CAPACITY * 2u), CMAC_E_SIZE);
    /* resolutions whose product overflows 32 bits saturate, never wrap: such a
     * layout can only be hashed */
    const uint32_t q_huge[4] = {65535, 65535, 65535, 65535};
    ck_assert_int_eq(cmac_layout_init(&L, lo, width, q_huge, 4096u), CMAC_OK);
    ck_assert_uint_eq(L.hashed, 1u);
    ck_assert_uint_eq(L.cells, 0u);
    ck_assert_uint_eq(L.stride[3], 0u); /* 65535^3 > 2^32 - 1 */
}
END_TEST

Suite *cmac_suite(void)
{
    Suite *s = suite_create("cmac");
    TCase *c = tcase_create("core");
    tcase_add_checked_fixture(c, setup, NULL);
    tcase_add_test(c, weight_counts);
    tcase_add_test(c, figure3_generalization);
    tcase_add_test(c, locality);
    tcase_add_test(c, direct_index_by_hand);
    tcase_add_test(c, update_rule);
    tcase_add_test(c, hash_vectors);
    tcase_add_test(c, hash_spread);
    suite_add_tcase(s, c);
    TCase *l = tcase_create("limits");
    tcase_add_checked_fixture(l, setup, NULL);
    tcase_add_test(l, indices_in_table);
    tcase_add_test(l, clamping);
    tcase_add_test(l, layout_errors);
    suite_add_tcase(s, l);
    return s;
}
