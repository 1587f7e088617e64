/* check_cspace.c - the configuration-space map of the default scenario. */
#include <check.h>

#include "sim/arm.h"
#include "sim/cspace.h"

static cspace_t map; /* 58 KB: not on the stack */
static scenario_t scn;

static void build(void)
{
    scn_default(&scn);
    cspace_build(&map, &scn);
}

START_TEST(test_fractions)
{
    /* PAPER-NOTES: about 61% of the joint box free, about 6% of that trapped */
    double free_frac = (double)map.n_free / (CSPACE_N * CSPACE_N);
    double trapped = (double)(map.n_free - map.n_reachable) / map.n_free;
    ck_assert_double_ge(free_frac, 0.58);
    ck_assert_double_le(free_frac, 0.64);
    ck_assert_double_ge(trapped, 0.04);
    ck_assert_double_le(trapped, 0.08);
}
END_TEST

START_TEST(test_counts_match_cells)
{
    int n_free = 0, n_reach = 0;
    for (int c = 0; c < CSPACE_CELLS; c++) {
        n_free += map.cell[c] != CS_BLOCKED;
        n_reach += map.cell[c] == CS_REACHABLE;
    }
    ck_assert_int_eq(n_free, map.n_free);
    ck_assert_int_eq(n_reach, map.n_reachable);
}
END_TEST

START_TEST(test_labels)
{
    double sol[2][2];
    ck_assert_int_eq(arm_ik(&scn, scn.dest, sol), 2);
    ck_assert_int_eq(cspace_label(&map, sol[0]), CS_REACHABLE);
    ck_assert_int_eq(cspace_label(&map, sol[1]), CS_REACHABLE);
    /* both links below the shelf A, link 1 near its upper limit: trapped */
    const double below[2] = {5.4, 0.0};
    double elbow[2], tip[2];
    arm_fk(below, elbow, tip);
    ck_assert(elbow[1] < -0.06 && tip[1] < -0.06 && elbow[0] < 0.0 && tip[0] < 0.0);
    ck_assert_int_eq(cspace_label(&map, below), CS_TRAPPED);
    ck_assert_int_eq(cspace_label(&map, (const double[2]){3.14159, 0.0}), CS_REACHABLE); /* upright */
    ck_assert_int_eq(cspace_label(&map, (const double[2]){1.5708, 0.0}), CS_BLOCKED);    /* through C */
    ck_assert_int_eq(cspace_label(&map, (const double[2]){0.5, 0.0}), CS_BLOCKED);       /* outside the box */
    ck_assert_int_eq(cspace_label(&map, (const double[2]){3.0, 2.4}), CS_BLOCKED);
}
END_TEST

START_TEST(test_no_obstacles)
{
    static cspace_t open;
    scenario_t s;
    scn_default(&s);
    s.n_obstacles = 0;
    cspace_build(&open, &s);
    ck_assert_int_eq(open.n_free, CSPACE_N * CSPACE_N);
    ck_assert_int_eq(open.n_reachable, open.n_free);
}
END_TEST

Suite *cspace_suite(void);

Suite *cspace_suite(void)
{
    Suite *su = suite_create("cspace");
    TCase *tc = tcase_create("core");
    tcase_add_unchecked_fixture(tc, build, NULL);
    tcase_add_test(tc, test_fractions);
    tcase_add_test(tc, test_counts_match_cells);
    tcase_add_test(tc, test_labels);
    tcase_add_test(tc, test_no_obstacles);
    suite_add_tcase(su, tc);
    return su;
}
