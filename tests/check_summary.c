/* check_summary.c - learn/summary.h's figures and eval_tally on counts whose answers are
 * worked out by hand, and the CSV readers on files written here. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "learn/eval.h"
#include "learn/summary.h"

/* n cycles of s successes, 0 collisions, 1000 trials and 20,000 steps each. */
static void flat(summary_cycle_t *c, int n, const uint32_t *s)
{
    for (int i = 0; i < n; i++)
        c[i] = (summary_cycle_t){s[i], 100u, 900u - s[i] / 2u, 20000u};
}

START_TEST(curve_known_answer)
{
    /* 16 cycles: 1100 for 8, then 1000 for 8. The plateau is the last 4 (1000). The
     * trailing 5-cycle means: cycle 10 (6-10) 1060 is 6% off, cycle 11 (7-11) 1040 is
     * 4%: reached at 11; a one-sided test would say cycle 5. */
    uint32_t s[16];
    for (int i = 0; i < 16; i++)
        s[i] = i < 8 ? 1100u : 1000u;
    s[14] = 1004u; /* in the tail: plateau (1000 + 1000 + 1004 + 1000) / 4 = 1001 */
    summary_cycle_t c[16];
    flat(c, 16, s);
    curve_summary_t r;
    curve_summarize(c, 16, &r);
    ck_assert_int_eq(r.cycles, 16);
    ck_assert_int_eq(r.tail, 4);
    ck_assert(r.plateau_s == 1001.0 && r.plateau_c == 100.0);
    ck_assert_int_eq(r.reached, 11);
    ck_assert_int_eq(r.best, 1); /* the earliest of the 1100s */
    ck_assert_uint_eq(r.best_s, 1100u);
    ck_assert_int_eq(r.window, 5);
    /* trials = s + 100 + 900 - s/2 per cycle: cycles 12-16 hold 5 * 1500 + 2 = 7502 */
    ck_assert_double_eq_tol(r.steps_per_trial, 100000.0 / 7502.0, 1e-12);
}
END_TEST

START_TEST(curve_short_and_never)
{
    /* 3 cycles: the tail is 1 cycle (500), the window all 3: mean 233 is not within 5% */
    const uint32_t s[3] = {100u, 100u, 500u};
    summary_cycle_t c[3];
    flat(c, 3, s);
    curve_summary_t r;
    curve_summarize(c, 3, &r);
    ck_assert(r.tail == 1 && r.plateau_s == 500.0);
    ck_assert_int_eq(r.reached, 0);
    ck_assert(r.best == 3 && r.window == 3);
}
END_TEST

START_TEST(paper_figures)
{
    const paper_figures_t *p = summary_paper("case2");
    ck_assert_ptr_nonnull(p);
    ck_assert(p->best == 113 && p->best_s == 4394u && p->motion_steps[1] == 44);
    ck_assert_int_eq(summary_paper("case1")->best, 114);
    ck_assert_ptr_null(summary_paper("case3"));
}
END_TEST

START_TEST(tally)
{
    const eval_start_t st[4] = {{"grid000", {0, 0}, CS_REACHABLE},
                                {"grid001", {0, 0}, CS_REACHABLE},
                                {"grid002", {0, 0}, CS_TRAPPED},
                                {"motion1", {0, 0}, CS_REACHABLE}};
    const eval_result_t res[4] = {{RL_EV_SUCCESS, 10, 2.0, 1.0},
                                  {RL_EV_LIMIT, 3, 0.0, 5.0},
                                  {RL_EV_NONE, 100, 0.0, 0.0},
                                  {RL_EV_SUCCESS, 30, 4.0, 3.0}};
    eval_tally_t r, a;
    eval_tally(st, res, 4, 1, &r);
    eval_tally(st, res, 4, 0, &a);
    ck_assert(r.n == 3 && r.success == 2 && r.collision == 1 && r.timeout == 0);
    ck_assert(a.n == 4 && a.success == 2 && a.collision == 1 && a.timeout == 1);
    ck_assert(a.steps == 40.0 && a.speed == 6.0 && a.change == 4.0);
}
END_TEST

START_TEST(read_back)
{
    char path[] = "/tmp/rlarm_check_summary_XXXXXX", err[256];
    FILE *f = fdopen(mkstemp(path), "w");
    ck_assert_ptr_nonnull(f);
    fputs(CSV_LOG_HEADER "1,10,2,3,400,0,1,1,0,0,0.1\n2,11,1,3,300,0,1,0,0,0,0.1\n", f);
    fclose(f);
    summary_cycle_t c[4];
    int n = 0;
    ck_assert_int_eq(csv_log_read(path, c, 4, &n, err, sizeof err), 0);
    ck_assert(n == 2 && c[1].successes == 11u && c[1].collisions == 1u && c[1].steps == 300u);
    f = fopen(path, "w");
    fputs(CSV_LOG_HEADER "1,10,2,3,400,0,1,1,0,0,0.1\n3,11,1,3,300,0,1,0,0,0,0.1\n", f);
    fclose(f);
    ck_assert_int_eq(csv_log_read(path, c, 4, &n, err, sizeof err), -1);
    ck_assert_msg(strstr(err, ":3: cycle") != NULL, "%s", err);
    eval_start_t st[2];
    eval_result_t res[2];
    f = fopen(path, "w");
    fputs(CSV_EVAL_HEADER "grid007,1.5,-0.25,trapped,timeout,100,,0.0000\n"
                          "motion1,2.6,1.1,reachable,success,11,25.5000,15.0000\n", f);
    fclose(f);
    ck_assert_int_eq(csv_eval_read(path, st, res, 2, &n, err, sizeof err), 0);
    ck_assert(n == 2 && !strcmp(st[1].name, "motion1") && st[0].label == CS_TRAPPED);
    ck_assert(res[0].outcome == RL_EV_NONE && res[1].outcome == RL_EV_SUCCESS);
    ck_assert(res[1].steps == 11 && res[1].arrival_speed == 25.5 && st[0].th[1] == -0.25);
    f = fopen(path, "w");
    fputs(CSV_EVAL_HEADER "grid007,1.5,-0.25,lost,timeout,100,,0.0000\n", f);
    fclose(f);
    ck_assert_int_eq(csv_eval_read(path, st, res, 2, &n, err, sizeof err), -1);
    ck_assert_msg(strstr(err, ":2: label") != NULL, "%s", err);
    remove(path);
}
END_TEST

Suite *summary_suite(void)
{
    Suite *s = suite_create("summary");
    TCase *c = tcase_create("core");
    tcase_add_test(c, curve_known_answer);
    tcase_add_test(c, curve_short_and_never);
    tcase_add_test(c, paper_figures);
    tcase_add_test(c, tally);
    tcase_add_test(c, read_back);
    suite_add_tcase(s, c);
    return s;
}
