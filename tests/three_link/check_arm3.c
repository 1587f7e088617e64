/* check_arm3.c - the three-link trainer (the trainer's sources built with
 * RLARM_JOINTS=3, as build/rlarm3): collisions of every link and joint, no
 * tunnelling, the 3-D configuration-space map, and a short training run that
 * improves. Its own runner: the suites of tests/check_*.c are 2-joint. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/tables.h"
#include "rlarm_ctrl.h"
#include "learn/eval.h"
#include "learn/train.h"
#include "sim/arm.h"
#include "sim/cspace.h"
#include "sim/scenario_check.h"

RLARM_STATIC_ASSERT(RLARM_JOINTS == 3, built_for_three_joints);

/* 1 when point (x, y) is in the closed rectangle r. */
static int in_rect(double x, double y, const scn_rect_t *r)
{
    return x >= r->x0 && x <= r->x1 && y >= r->y0 && y <= r->y1;
}

/* Random configurations against a brute-force test: 400 points along every link.
 * A sampled hit must be reported as that link (the first link hit, in link
 * order) and a reported miss has no sampled hit; every link is seen hitting. */
START_TEST(test_every_link_collides)
{
    scenario_t s;
    scn_default(&s);
    prng_t g;
    prng_seed(&g, 7u, 1u);
    int hits[3] = {0, 0, 0};
    for (int n = 0; n < 20000; n++) {
        double th[3], p[4][2];
        for (int j = 0; j < 3; j++)
            th[j] = s.th_min[j] + 1e-6 + (s.th_max[j] - s.th_min[j] - 2e-6) *
                                              ((double)prng_u32(&g) / 4294967296.0);
        arm_points(&s, th, p);
        int first = -1;
        for (int l = 0; l < 3 && first < 0; l++)
            for (int k = 0; k <= 400 && first < 0; k++) {
                const double f = k / 400.0;
                const double x = p[l][0] + f * (p[l + 1][0] - p[l][0]);
                const double y = p[l][1] + f * (p[l + 1][1] - p[l][1]);
                for (int o = 0; o < s.n_obstacles; o++)
                    if (in_rect(x, y, &s.obs[o]))
                        first = l;
            }
        rl_event_t ev;
        const int c = arm_collides(&s, th, &ev);
        if (first >= 0) {
            ck_assert_int_eq(ev.kind, RL_EV_OBSTACLE);
            ck_assert_int_le(ev.joint, first);
            hits[first]++;
        } else if (!c) {
            ck_assert_int_eq(ev.kind, RL_EV_NONE);
        }
    }
    for (int l = 0; l < 3; l++)
        ck_assert_int_gt(hits[l], 100);
}
END_TEST

START_TEST(test_joint_limits)
{
    scenario_t s;
    scn_default(&s);
    for (int j = 0; j < 3; j++) {
        for (int side = 0; side < 2; side++) {
            double th[3] = {SCN_PI, 0.3, -0.2}; /* upright, free */
            rl_event_t ev;
            ck_assert(!arm_collides(&s, th, &ev));
            th[j] = side ? s.th_max[j] + 1e-9 : s.th_min[j] - 1e-9;
            ck_assert(arm_collides(&s, th, &ev));
            ck_assert_int_eq(ev.kind, RL_EV_LIMIT);
            ck_assert_int_eq(ev.joint, j);
        }
    }
    double th[3] = {SCN_PI, 0.3, NAN};
    rl_event_t ev;
    ck_assert(arm_collides(&s, th, &ev) && ev.kind == RL_EV_LIMIT && ev.joint == 2);
}
END_TEST

/* Link 3 spun fast past a short thin wall that neither the start nor the end of
 * the step touches: the checks between substeps find it; with check_step larger
 * than the motion they would not (the link would tunnel). */
START_TEST(test_no_tunnelling)
{
    scenario_t s;
    scn_default(&s);
    s.n_obstacles = 1;
    s.obs[0] = (scn_rect_t){0.47, 0.03, 0.48, 0.031};
    s.dest[0] = -0.3; /* far away */
    s.dest[1] = 0.0;
    /* straight to the right, joint 3 turning link 3 up (phi3 grows: thd3 < 0) */
    const arm_state_t start = {{SCN_PI / 2, 0.0, 0.0}, {0.0, 0.0, -40.0}};
    const double tau[3] = {0.0, 0.0, 0.0};
    double p[4][2];
    arm_state_t st = start;
    rl_event_t ev;
    arm_step(&s, &st, tau, 1, &ev); /* free: where does the step end? */
    arm_points(&s, st.th, p);
    ck_assert_double_gt(atan2(p[3][1] - p[2][1], p[3][0] - p[2][0]), 0.5); /* well past */
    ck_assert(!arm_collides(&s, st.th, &ev));
    st = start;
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_OBSTACLE);
    ck_assert_int_eq(ev.joint, 2);
    ck_assert(!arm_collides(&s, st.th, &ev)); /* the state is the last one before it */
    s.check_step = 1.0;
    st = start;
    arm_step(&s, &st, tau, 0, &ev);
    ck_assert_int_eq(ev.kind, RL_EV_NONE);
}
END_TEST

START_TEST(test_default_is_valid)
{
    scenario_t s;
    char err[256];
    scn_default(&s);
    ck_assert_int_eq(s.model, ARM_MODEL_RIGID);
    ck_assert_int_eq(scn_validate(&s, err, sizeof err), 0);
    s.model = ARM_MODEL_PAPER;
    ck_assert_int_eq(scn_validate(&s, err, sizeof err), -1);
    ck_assert(strstr(err, "model") != NULL);
}
END_TEST

/* ---- the 3-D map ------------------------------------------------------------- */

static cspace_t map;
static scenario_t mscn;

static void build_map(void)
{
    scn_default(&mscn);
    cspace_build(&map, &mscn);
}

START_TEST(test_map)
{
    int n_free = 0, n_reach = 0;
    for (int c = 0; c < CSPACE_CELLS; c++) {
        n_free += map.cell[c] != CS_BLOCKED;
        n_reach += map.cell[c] == CS_REACHABLE;
    }
    ck_assert_int_eq(n_free, map.n_free);
    ck_assert_int_eq(n_reach, map.n_reachable);
    /* trapped starts exist (below A) but are few */
    ck_assert_int_gt(map.n_free - map.n_reachable, 0);
    ck_assert_double_lt((double)(map.n_free - map.n_reachable) / map.n_free, 0.15);
    /* links 2 and 3 in line give the paper's arm: its IK solutions of D, and the
     * motions' starts, are reachable; straight below the shelf A is trapped */
    const double ik[2][3] = {{3.164, -0.827, 0.0}, {4.028, 0.827, 0.0}};
    for (int k = 0; k < 2; k++)
        ck_assert_int_eq(cspace_label(&map, ik[k]), CS_REACHABLE);
    ck_assert_int_eq(cspace_label(&map, (const double[3]){2.643, 1.080, 0.0}), CS_REACHABLE);
    ck_assert_int_eq(cspace_label(&map, (const double[3]){5.4, 0.0, 0.0}), CS_TRAPPED);
    ck_assert_int_eq(cspace_label(&map, (const double[3]){0.5, 0.0, 0.0}), CS_BLOCKED);
    /* every cell with its tip at D is reachable */
    for (int c = 0; c < CSPACE_CELLS; c += 7) {
        double th[3];
        cspace_centre(&map, c, th);
        if (map.cell[c] != CS_BLOCKED && arm_at_dest(&mscn, th))
            ck_assert_int_eq(map.cell[c], CS_REACHABLE);
    }
}
END_TEST

/* ---- a short training run ------------------------------------------------------ */

static float w[PRESET_3LINK_SIZE * RLARM_FUNCS];

START_TEST(test_training_improves)
{
    scenario_t s;
    preset_t p;
    trainer_t t;
    scn_default(&s);
    ck_assert_int_eq(preset_get(PRESET_3LINK, &s, 0, &p), 0);
    ck_assert_uint_eq(p.layout.size, PRESET_3LINK_SIZE);
    ck_assert_uint_eq(p.layout.hashed, 1u);
    ck_assert_int_eq(preset_get("case2", &s, 0, &p), -1); /* a 2-joint preset */
    ck_assert_int_eq(preset_get(PRESET_3LINK, &s, 0, &p), 0);
    ck_assert_int_eq(trainer_init(&t, &s, &p, w, 1, 1), AGENT_OK);
    train_stats_t first, middle, last;
    memset(&first, 0, sizeof first);
    memset(&middle, 0, sizeof middle);
    memset(&last, 0, sizeof last);
    for (int c = 0; c < 30; c++)
        trainer_cycle(&t, 5000u, c < 5 ? &first : c < 25 ? &middle : &last);
    /* cycles 26-30 against 1-5 (seed 1 measured: successes 281 against 163,
     * steps 186 k against 137 k; the distal joints' small sigma explores slowly) */
    ck_assert_uint_gt(last.successes, first.successes * 15u / 10u);
    ck_assert_uint_gt(last.steps, first.steps * 12u / 10u);
}
END_TEST

/* The preset's actor constants per joint: the shoulder's in the scale of each
 * joint's torque limit (20, 5, 1.5 Nm: r = 1, 1/4, 3/40), beta by r^2. */
START_TEST(test_preset_joint_constants)
{
    scenario_t s;
    preset_t p;
    scn_default(&s);
    ck_assert_int_eq(preset_get(PRESET_3LINK, &s, 0, &p), 0);
    const learner_params_t *q = &p.params;
    const double mu[3] = {20.0, 5.0, 1.5}, smin[3] = {0.5, 0.125, 0.0375},
                 smax[3] = {10.0, 2.5, 0.75}, beta[3] = {0.1, 0.00625, 0.0005625};
    for (int j = 0; j < 3; j++) {
        ck_assert_double_eq_tol((double)q->mu_max[j], mu[j], 1e-6 * mu[j]);
        ck_assert_double_eq_tol((double)q->sigma_min[j], smin[j], 1e-6 * smin[j]);
        ck_assert_double_eq_tol((double)q->sigma_max[j], smax[j], 1e-6 * smax[j]);
        ck_assert_double_eq_tol((double)q->sigma_init[j], smax[j], 1e-6 * smax[j]);
        ck_assert_double_eq_tol((double)q->beta[j], beta[j], 1e-6 * beta[j]);
    }
}
END_TEST

/* A three-joint tables file keeps every joint's constants (format version 2) and
 * checks each joint's weights against that joint's own bounds. */
START_TEST(test_tables_per_joint)
{
    static float tw[64 * RLARM_FUNCS], back[64 * RLARM_FUNCS];
    static unsigned char buf[256 + sizeof tw];
    scenario_t s;
    preset_t p;
    scn_default(&s);
    ck_assert_int_eq(preset_get(PRESET_3LINK, &s, 64u, &p), 0);
    learner_t l;
    ck_assert_int_eq(learner_init(&l, &p.params, tw, 64u, 1), LEARNER_OK);
    tbl_meta_t m;
    memset(&m, 0, sizeof m);
    m.layout = p.layout;
    strcpy(m.preset, PRESET_3LINK);
    m.params = p.params;
    prng_seed(&m.prng, 1, 54);
    m.dt = 0.02f;
    m.torque_max = 20.0f;
    char dir[] = "/tmp/rlarm_arm3_XXXXXX", path[64], err[256];
    ck_assert_ptr_nonnull(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/t.bin", dir);
    ck_assert_int_eq(tbl_save(path, &m, tw, err, sizeof err), 0);
    FILE *f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    const size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    remove(path);
    rmdir(dir);
    ck_assert_uint_eq(n, TBL_HEADER_BYTES + sizeof tw + 4u);
    tbl_meta_t got;
    ck_assert_int_eq(tbl_parse(buf, n, "t.bin", &got, back, 64 * RLARM_FUNCS, err, sizeof err), 0);
    ck_assert_mem_eq(&got.params, &p.params, sizeof p.params);
    /* 1.25 (= 5 Nm / K) is joint 2's mu bound, beyond joint 3's 0.375 */
    const struct { int f; int ok; } cases[] = {{RLARM_F_MU(1), 1}, {RLARM_F_MU(2), 0},
                                               {RLARM_F_MU(0), 1}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const float v = 1.25f;
        const size_t off = TBL_HEADER_BYTES + 4u * (5u * RLARM_FUNCS + (size_t)cases[i].f);
        unsigned char work[sizeof buf];
        memcpy(work, buf, n);
        memcpy(work + off, &v, 4); /* little-endian hosts, as the format */
        const uint32_t crc = ctrl_crc32(0, work, n - 4);
        for (int b = 0; b < 4; b++)
            work[n - 4 + (size_t)b] = (unsigned char)(crc >> (8 * b));
        const int rc = tbl_parse(work, n, "t.bin", &got, back, 64 * RLARM_FUNCS, err, sizeof err);
        ck_assert_msg(cases[i].ok ? rc == 0 : rc == TBL_E_VALUE, "case %zu: %d %s", i, rc, err);
    }
}
END_TEST

static Suite *arm3_suite(void)
{
    Suite *su = suite_create("arm3");
    TCase *c = tcase_create("collisions");
    tcase_add_test(c, test_every_link_collides);
    tcase_add_test(c, test_joint_limits);
    tcase_add_test(c, test_no_tunnelling);
    tcase_add_test(c, test_default_is_valid);
    tcase_add_test(c, test_preset_joint_constants);
    tcase_add_test(c, test_tables_per_joint);
    suite_add_tcase(su, c);
    TCase *m = tcase_create("cspace");
    tcase_add_unchecked_fixture(m, build_map, NULL);
    tcase_add_test(m, test_map);
    suite_add_tcase(su, m);
    TCase *t = tcase_create("training");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, test_training_improves);
    suite_add_tcase(su, t);
    return su;
}

int main(void)
{
    SRunner *sr = srunner_create(arm3_suite());
    srunner_run_all(sr, CK_NORMAL);
    const int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
