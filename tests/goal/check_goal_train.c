/* check_goal_train.c - the goal-conditioned trainer (the trainer's sources built with
 * RLARM_GOAL_INPUTS=2, as build/rlarm-goal): the goal inputs of the trainer's input
 * vector, the 6-D tiles and their hash, the destination sampler's rule, the
 * reachability labels of a destination, the goal evaluation set and a short
 * training run that improves. Its own runner: the suites of tests/check_*.c are the
 * fixed-destination build's. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/scenario_file.h"
#include "io/tables.h"
#include "learn/eval.h"
#include "learn/train.h"
#include "sim/arm.h"
#include "sim/cspace.h"
#include "sim/scenario_check.h"

RLARM_STATIC_ASSERT(RLARM_JOINTS == 2 && RLARM_GOAL_INPUTS == 2 && RLARM_INPUTS == 6,
                    built_for_two_joints_and_two_goal_inputs);

static double uniform(prng_t *g, double lo, double hi)
{
    return lo + (hi - lo) * ((double)prng_u32(g) / 4294967296.0);
}

/* ---- the goal inputs ------------------------------------------------------------ */

/* What an episode's learner saw: its inputs, step by step. */
typedef struct {
    int n;
    float x[200][RLARM_INPUTS];
} seen_t;

static int record(void *ctx, const float *x, float r, int end, float *tau)
{
    seen_t *s = ctx;
    (void)r;
    if (s->n < 200)
        memcpy(s->x[s->n++], x, sizeof s->x[0]);
    if (end == AGENT_GO)
        tau[0] = tau[1] = 3.0f; /* a motion, so that the goal inputs change */
    return 0;
}

/* The trainer's input in an episode: the joint state, then goal_inputs of it for
 * the scenario's D, bit for bit (the MCU's function); and the error is D - tip
 * within float rounding of the double kinematics (arm_fk). */
START_TEST(test_episode_inputs_are_goal_inputs)
{
    scenario_t s;
    preset_t p;
    scn_default(&s);
    ck_assert_int_eq(preset_get(PRESET_GOAL, &s, 0, &p), 0);
    ck_assert_uint_eq(p.goal.enc, GOAL_ENC_ERROR);
    s.dest[0] = 0.25;
    s.dest[1] = -0.2;
    static seen_t seen;
    seen.n = 0;
    arm_state_t start = {{2.6, 1.0}, {0.0, 0.0}};
    train_stats_t st;
    memset(&st, 0, sizeof st);
    rl_event_kind_t end;
    ck_assert_int_eq(trainer_episode(&s, &p.goal, arm_step, &start, record, &seen, &st, &end), 0);
    ck_assert_int_gt(seen.n, 2);
    const float d[2] = {0.25f, -0.2f};
    for (int i = 0; i < seen.n; i++) {
        float want[RLARM_INPUTS];
        memcpy(want, seen.x[i], sizeof want);
        goal_inputs(&p.goal, d, want);
        ck_assert_mem_eq(want, seen.x[i], sizeof want);
        double th[2] = {seen.x[i][0], seen.x[i][2]}, elbow[2], tip[2];
        arm_fk(th, elbow, tip);
        ck_assert_double_eq_tol(seen.x[i][4], 0.25 - tip[0], 1e-6);
        ck_assert_double_eq_tol(seen.x[i][5], -0.2 - tip[1], 1e-6);
    }
    /* the arm moved: the error is not the same at the end */
    ck_assert(seen.x[0][4] != seen.x[seen.n - 1][4]);
    /* the absolute encoding gives D itself */
    p.goal.enc = GOAL_ENC_ABS;
    float x[RLARM_INPUTS];
    trainer_observe(&p.goal, s.dest, &start, x);
    ck_assert_float_eq(x[4], 0.25f);
    ck_assert_float_eq(x[5], -0.2f);
    ck_assert_float_eq(x[0], 2.6f);
}
END_TEST

/* ---- 6-D tiles and the hash -------------------------------------------------------- */

/* The elements of x in tiling k, from rlarm_cmac.h's definition. */
static void ref_elements(const cmac_layout_t *L, const float x[RLARM_INPUTS], uint32_t k,
                         uint32_t e[RLARM_INPUTS])
{
    for (int i = 0; i < RLARM_INPUTS; i++) {
        const float u = (x[i] - L->lo[i]) * ((float)RLARM_CMAC_K / L->width[i]);
        const uint32_t top = L->q[i] * RLARM_CMAC_K - 1u;
        const uint32_t f = !(u >= 1.0f) ? 0u : u >= (float)top ? top : (uint32_t)u;
        e[i] = (f + k) / RLARM_CMAC_K;
        if (e[i] > L->q[i] - 1u)
            e[i] = L->q[i] - 1u;
    }
}

/* rlarm_cmac.h's cell of tiling k, written out here: direct (k prod(q) + sum of the
 * elements times their strides) or the hash. */
static uint32_t ref_cell(const cmac_layout_t *L, const float x[RLARM_INPUTS], uint32_t k)
{
    uint32_t e[RLARM_INPUTS];
    ref_elements(L, x, k, e);
    if (!L->hashed) {
        uint32_t c = 0, stride = 1, cells = 1;
        for (int i = 0; i < RLARM_INPUTS; i++)
            cells *= L->q[i];
        for (int i = 0; i < RLARM_INPUTS; i++) {
            c += e[i] * stride;
            stride *= L->q[i];
        }
        return k * cells + c;
    }
    uint32_t h = 2166136261u;
    h = (h ^ k) * 16777619u;
    for (int i = 0; i < RLARM_INPUTS; i++)
        h = (h ^ e[i]) * 16777619u;
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h & (L->size - 1u);
}

/* Random 6-D inputs: cmac_tiles against ref_cell; how many change their cells when
 * goal input 2 moves by step (m). */
static int tiles_match(const cmac_layout_t *L, const scenario_t *s, float step)
{
    prng_t g;
    prng_seed(&g, 5u, 2u);
    int moved = 0;
    for (int n = 0; n < 5000; n++) {
        float x[RLARM_INPUTS];
        uint32_t t[RLARM_CMAC_K], t2[RLARM_CMAC_K];
        for (int j = 0; j < 2; j++) {
            x[2 * j] = (float)uniform(&g, s->th_min[j], s->th_max[j]);
            x[2 * j + 1] = (float)uniform(&g, -14.0, 14.0);
        }
        x[4] = (float)uniform(&g, -0.8, 0.8);
        x[5] = (float)uniform(&g, -0.8, 0.8);
        cmac_tiles(L, x, t);
        for (uint32_t k = 0; k < RLARM_CMAC_K; k++) {
            ck_assert_uint_eq(t[k], ref_cell(L, x, k));
            ck_assert_uint_lt(t[k], L->size);
        }
        x[5] += step;
        cmac_tiles(L, x, t2);
        int same = 1;
        for (int k = 0; k < RLARM_CMAC_K; k++)
            same &= t[k] == t2[k];
        moved += !same;
    }
    return moved;
}

START_TEST(test_goal_tiles)
{
    scenario_t s;
    preset_t p;
    scn_default(&s);
    ck_assert_int_eq(preset_get("case2", &s, 0, &p), -1); /* no fixed-D preset here */
    ck_assert_int_eq(preset_get(PRESET_GOAL, &s, 0, &p), 0);
    /* the default: 3 x 0.32 m per goal input, direct: 4 x 12^2 x 6^2 x 3^2 cells */
    const cmac_layout_t *L = &p.layout;
    ck_assert_uint_eq(L->q[4], 3u);
    ck_assert_float_eq(L->width[5], 0.32f);
    ck_assert_float_eq(L->lo[4], -0.48f);
    ck_assert_uint_eq(L->q[0], 12u);
    ck_assert_uint_eq(L->size, 186624u);
    ck_assert_uint_eq(L->hashed, 0u);
    /* errors saturated at either end (below -0.48 or above 0.16 m: 61% of the draws)
     * may keep their cells */
    ck_assert_int_gt(tiles_match(L, &s, 0.32f), 1500);
    /* 6 elements do not fit in 2^18 direct cells: hashed into them */
    preset_t p6 = p;
    ck_assert_int_eq(preset_goal_inputs(&p6, GOAL_ENC_ERROR, 6u, 0u), 0);
    ck_assert_uint_eq(p6.layout.size, PRESET_GOAL_SIZE);
    ck_assert_uint_eq(p6.layout.hashed, 1u);
    ck_assert_float_eq(p6.layout.width[4], 0.16f);
    ck_assert_int_gt(tiles_match(&p6.layout, &s, 0.16f), 2500);
    /* another size and encoding keep the joint inputs */
    ck_assert_int_eq(preset_goal_inputs(&p6, GOAL_ENC_ABS, 8u, 65536u), 0);
    ck_assert_uint_eq(p6.layout.q[5], 8u);
    ck_assert_float_eq(p6.layout.width[4], 0.12f);
    ck_assert_uint_eq(p6.layout.q[2], 12u);
    ck_assert_float_eq(p6.layout.width[1], 4.0f);
    ck_assert_uint_eq(p6.layout.size, 65536u);
    ck_assert_uint_eq(p6.goal.enc, GOAL_ENC_ABS);
    ck_assert_int_eq(preset_goal_inputs(&p6, GOAL_ENC_ABS, 0u, 0u), -1);
    ck_assert_int_eq(preset_goal_inputs(&p6, 7u, 6u, 0u), -1);
    ck_assert_int_eq(preset_goal_inputs(&p6, GOAL_ENC_ERROR, 6u, 1000u), -1); /* not 2^n */
}
END_TEST

/* ---- the destination sampler ------------------------------------------------------ */

/* Distance from p to the closed rectangle r, m. */
static double rect_distance(const double p[2], const scn_rect_t *r)
{
    const double dx = p[0] < r->x0 ? r->x0 - p[0] : p[0] > r->x1 ? p[0] - r->x1 : 0.0;
    const double dy = p[1] < r->y0 ? r->y0 - p[1] : p[1] > r->y1 ? p[1] - r->y1 : 0.0;
    return sqrt(dx * dx + dy * dy);
}

START_TEST(test_dest_sampler_rule)
{
    scenario_t s;
    scn_default(&s);
    ck_assert_double_eq(s.goal_margin, 0.05);
    prng_t g;
    prng_seed(&g, 11u, 3u);
    int left = 0;
    for (int n = 0; n < 3000; n++) {
        double d[2], sol[2][2];
        trainer_random_dest(&s, &g, d);
        for (int k = 0; k < s.n_obstacles; k++)
            ck_assert_double_ge(rect_distance(d, &s.obs[k]), 0.05);
        /* reachable: an inverse-kinematics solution in the joint box, collision-free */
        ck_assert_int_ge(arm_ik(&s, d, sol), 1);
        rl_event_t ev;
        ck_assert(!arm_collides(&s, sol[0], &ev) || !arm_collides(&s, sol[1], &ev));
        left += d[0] < 0.0;
    }
    ck_assert_int_gt(left, 300); /* both sides of the workspace */
    /* a larger margin is obeyed too */
    s.goal_margin = 0.15;
    for (int n = 0; n < 500; n++) {
        double d[2];
        trainer_random_dest(&s, &g, d);
        for (int k = 0; k < s.n_obstacles; k++)
            ck_assert_double_ge(rect_distance(d, &s.obs[k]), 0.15);
    }
}
END_TEST

/* The scenario key: read, range-checked by name, hashed. */
START_TEST(test_goal_margin_key)
{
    char path[] = "/tmp/rlarm-goal-scn-XXXXXX";
    const int fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    FILE *f = fdopen(fd, "w");
    fputs("goal_margin = 0.08\n", f);
    fclose(f);
    scenario_t s, d;
    char err[600];
    scn_default(&d);
    scn_default(&s);
    ck_assert_int_eq(scn_load(&s, path, err, sizeof err), 0);
    ck_assert_double_eq(s.goal_margin, 0.08);
    ck_assert_uint_ne(scn_hash(&s), scn_hash(&d));
    f = fopen(path, "w");
    fputs("goal_margin = 0.3\n", f);
    fclose(f);
    ck_assert_int_eq(scn_load(&s, path, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "goal_margin"));
    ck_assert_ptr_nonnull(strstr(err, "[0, 0.2]"));
    unlink(path);
}
END_TEST

/* ---- reachability labels ------------------------------------------------------------ */

static cspace_t map, fresh;

START_TEST(test_reach_labels)
{
    scenario_t s;
    scn_default(&s);
    cspace_build(&map, &s);
    const int free_cells = map.n_free;
    ck_assert_int_gt(map.n_reachable, 0);
    /* a D inside obstacle B: both IK solutions put the tip in it, no start reaches it */
    s.dest[0] = 0.18;
    s.dest[1] = 0.39;
    cspace_set_dest(&map, &s);
    ck_assert_int_eq(map.n_reachable, 0);
    /* beyond reach (|D| = 0.6 m > 0.48 m) */
    s.dest[0] = 0.6;
    s.dest[1] = 0.0;
    cspace_set_dest(&map, &s);
    ck_assert_int_eq(map.n_reachable, 0);
    ck_assert_int_eq(map.n_free, free_cells);
    /* a free D: cspace_set_dest is cspace_build's map for it, cell for cell */
    s.dest[0] = 0.38;
    s.dest[1] = 0.20;
    cspace_set_dest(&map, &s);
    cspace_build(&fresh, &s);
    ck_assert_int_gt(map.n_reachable, 0);
    ck_assert_int_eq(map.n_reachable, fresh.n_reachable);
    ck_assert_mem_eq(map.cell, fresh.cell, sizeof map.cell);
    /* and the cell of an IK solution of D is reachable */
    double sol[2][2];
    ck_assert_int_ge(arm_ik(&s, s.dest, sol), 1);
    rl_event_t ev;
    const int k = arm_collides(&s, sol[0], &ev) ? 1 : 0;
    ck_assert_int_eq(cspace_label(&map, sol[k]), CS_REACHABLE);
}
END_TEST

/* The goal evaluation set: fixed (the same twice), labelled by each pair's D, and
 * with a jump each pair starts toward another D. */
static eval_start_t set_a[EVAL_MAX_STARTS], set_b[EVAL_MAX_STARTS];

START_TEST(test_goal_eval_set)
{
    scenario_t s;
    scn_default(&s);
    cspace_build(&map, &s);
    int pairs = 0, pairs_b = 0;
    const int n = eval_goal_pairs(&s, &map, 0, set_a, EVAL_MAX_STARTS, &pairs);
    ck_assert_int_eq(pairs, EVAL_GOAL_PAIRS);
    ck_assert_int_gt(n, pairs + 100 * EVAL_GOAL_GRID_STARTS);
    ck_assert_int_eq(eval_goal_pairs(&s, &map, 0, set_b, EVAL_MAX_STARTS, &pairs_b), n);
    ck_assert_mem_eq(set_a, set_b, sizeof set_a[0] * (size_t)n);
    int reach = 0;
    for (int i = 0; i < pairs; i++)
        reach += set_a[i].label == CS_REACHABLE;
    /* about 88% of random pairs are reachable (the prototype) */
    ck_assert_int_gt(reach, 800);
    ck_assert_int_lt(reach, 960);
    /* spot checks of labels against a fresh map of the pair's D */
    for (int i = 0; i < 40; i++) {
        scenario_t t = s;
        t.dest[0] = set_a[i].dest[0];
        t.dest[1] = set_a[i].dest[1];
        cspace_build(&fresh, &t);
        ck_assert_int_eq(set_a[i].label == CS_REACHABLE,
                         cspace_label(&fresh, set_a[i].th) == CS_REACHABLE);
    }
    ck_assert_int_eq(eval_goal_pairs(&s, &map, 30, set_b, EVAL_MAX_STARTS, &pairs_b), pairs);
    ck_assert_double_eq(set_b[0].first[0], set_a[1].dest[0]);
    ck_assert_double_eq(set_b[0].dest[1], set_a[0].dest[1]);
    ck_assert_int_eq(set_b[7].jump, 30);
}
END_TEST

/* ---- a short training run ----------------------------------------------------------- */

static float w[RLARM_CMAC_CAPACITY * RLARM_FUNCS];

START_TEST(test_training_improves)
{
    scenario_t s;
    preset_t p;
    trainer_t t;
    scn_default(&s);
    ck_assert_int_eq(preset_get(PRESET_GOAL, &s, 0, &p), 0);
    ck_assert_int_eq(trainer_init(&t, &s, &p, w, 1, 1), AGENT_OK);
    train_stats_t first, middle, last;
    memset(&first, 0, sizeof first);
    memset(&middle, 0, sizeof middle);
    memset(&last, 0, sizeof last);
    for (int c = 0; c < 20; c++)
        trainer_cycle(&t, 5000u, c < 5 ? &first : c < 15 ? &middle : &last);
    /* cycles 16-20 against 1-5 (seed 1 measured: see the assertion's message) */
    ck_assert_msg(last.successes > first.successes * 3u / 2u, "successes %u against %u",
                  last.successes, first.successes);
    ck_assert_uint_lt(last.obstacle_hits + last.limit_hits,
                      first.obstacle_hits + first.limit_hits);
}
END_TEST

static Suite *goal_suite(void)
{
    Suite *su = suite_create("goal");
    TCase *c = tcase_create("inputs");
    tcase_add_test(c, test_episode_inputs_are_goal_inputs);
    tcase_add_test(c, test_goal_tiles);
    tcase_add_test(c, test_dest_sampler_rule);
    tcase_add_test(c, test_goal_margin_key);
    suite_add_tcase(su, c);
    TCase *m = tcase_create("labels");
    tcase_set_timeout(m, 60);
    tcase_add_test(m, test_reach_labels);
    tcase_add_test(m, test_goal_eval_set);
    suite_add_tcase(su, m);
    TCase *t = tcase_create("training");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, test_training_improves);
    suite_add_tcase(su, t);
    return su;
}

int main(void)
{
    SRunner *sr = srunner_create(goal_suite());
    srunner_run_all(sr, CK_NORMAL);
    const int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
