/* check_agent.c - the one on-line learning step: its documented order, terminal,
 * timeout and reset by hand, and the learning controller against the trainer. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "io/ctab.h"
#include "rlarm_agent.h"
#include "rlarm_ctrl.h"
#include "rlarm_reward.h"
#include "learn/train.h"

static scenario_t scn;
static preset_t direct, hashed;
static learner_params_t par;
static float w[RLARM_CMAC_CAPACITY * RLARM_FUNCS], w_ref[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static agent_t a;

static void setup(void)
{
    scn_default(&scn);
    ck_assert_int_eq(preset_get("case2", &scn, 0, &direct), 0);
    ck_assert_int_eq(preset_get("case2", &scn, 4096, &hashed), 0);
    par = direct.params;
}

/* A state inside the CMAC's covered box (a few steps outside it: clamped). */
static void random_state(prng_t *g, float x[RLARM_INPUTS])
{
    for (int i = 0; i < RLARM_INPUTS; i++) {
        const float span = i % 2 ? 14.0f : 3.5f;
        const float mid = i == 0 ? 3.14f : 0.0f;
        x[i] = mid + span * (2.0f * prng_uniform(g) - 1.0f);
    }
}

/* rlarm_agent.h's three stages written out with the learner's own calls, on a
 * hashed table so that visits share cells: the agent must give the same torques
 * and the same weights, bit for bit, over a long run of steps of every kind. */
START_TEST(documented_order)
{
    const cmac_layout_t *L = &hashed.layout;
    learner_t ref;
    prng_t noise, g;
    uint32_t t_prev[RLARM_CMAC_K];
    float e_prev[2 * RLARM_JOINTS], v_prev = 0.0f;
    int pending = 0, ends[3] = {0, 0, 0};
    ck_assert_int_eq(agent_init(&a, L, &par, w, 1, 9u), AGENT_OK);
    ck_assert_int_eq(learner_init(&ref, &par, w_ref, L->size, 1), LEARNER_OK);
    prng_seed(&noise, 9u, AGENT_PRNG_STREAM);
    prng_seed(&g, 4u, 4u);
    for (int n = 0; n < 20000; n++) {
        float x[RLARM_INPUTS], tau[RLARM_JOINTS], tau_ref[RLARM_JOINTS], out[RLARM_FUNCS];
        uint32_t t[RLARM_CMAC_K];
        const uint32_t pick = prng_u32(&g) % 16u;
        const int end = pick == 0 ? AGENT_TERMINAL : pick == 1 ? AGENT_TIMEOUT : AGENT_GO;
        const float r = 60.0f * prng_uniform(&g) - 30.0f;
        random_state(&g, x);
        ends[end]++;
        agent_step(&a, x, r, end, tau);

        float v_next = 0.0f;
        if (end != AGENT_TERMINAL) {
            cmac_tiles(L, x, t);
            cmac_read(w_ref, t, out);
            v_next = out[RLARM_F_V];
        }
        if (pending)
            learner_update(&ref, t_prev, e_prev,
                           learner_td_error(&ref, r, v_prev, v_next, end == AGENT_TERMINAL));
        if (end != AGENT_GO) {
            learner_reset(&ref);
            pending = 0;
            ck_assert_uint_eq(a.pending, 0u);
            continue;
        }
        cmac_read(w_ref, t, out);
        learner_act(out, &noise, tau_ref, e_prev);
        memcpy(t_prev, t, sizeof t_prev);
        v_prev = out[RLARM_F_V];
        pending = 1;
        for (int j = 0; j < RLARM_JOINTS; j++)
            ck_assert_float_eq(tau[j], tau_ref[j]);
    }
    ck_assert_int_gt(ends[AGENT_TERMINAL], 100);
    ck_assert_int_gt(ends[AGENT_TIMEOUT], 100);
    ck_assert_mem_eq(w, w_ref, sizeof(float) * cmac_weights(L));
}
END_TEST

/* From Section 8.1's start values (V = mu = 0, sigma = 10), a step and a terminal
 * success of r = 50: eps = 50 (V(terminal) = 0), so each of the K V weights moves
 * by alpha * 50 / K = 1.25 and each mu weight by beta * 50 * e_mu / K with
 * e_mu = tau / sigma^2 = tau / 100 (eqs. 5, 6, 9, 10); nothing else changes. */
START_TEST(terminal_by_hand)
{
    const cmac_layout_t *L = &direct.layout;
    const float x[RLARM_INPUTS] = {2.6f, 0.3f, 1.0f, -0.7f};
    float tau[RLARM_JOINTS];
    ck_assert_int_eq(agent_init(&a, L, &par, w, 1, 3u), AGENT_OK);
    memcpy(w_ref, w, sizeof(float) * cmac_weights(L));
    agent_step(&a, x, 123.0f, AGENT_GO, tau); /* the first reward of a trial is ignored */
    ck_assert_mem_eq(w, w_ref, sizeof(float) * cmac_weights(L));
    const uint32_t *t = a.tiles;
    uint32_t tiles[RLARM_CMAC_K];
    memcpy(tiles, t, sizeof tiles);
    agent_step(&a, NULL, 50.0f, AGENT_TERMINAL, NULL);
    ck_assert_uint_eq(a.pending, 0u);
    ck_assert_uint_eq(a.learner.count, 0u);
    for (int k = 0; k < RLARM_CMAC_K; k++) {
        float *cell = w + tiles[k] * RLARM_FUNCS;
        ck_assert_float_eq_tol(cell[RLARM_F_V], 1.25f, 1e-6f);
        for (int j = 0; j < RLARM_JOINTS; j++) {
            const double d = fmin(5.0, fmax(-5.0, 0.1 * 50.0 * tau[j] / 100.0 / 4.0));
            ck_assert_double_eq_tol(cell[RLARM_F_MU(j)], d, 1e-6);
        }
        memcpy(cell, w_ref + tiles[k] * RLARM_FUNCS, sizeof(float) * RLARM_FUNCS);
    }
    ck_assert_mem_eq(w, w_ref, sizeof(float) * cmac_weights(L)); /* no other cell moved */
}
END_TEST

/* A timeout bootstraps from V(x) and draws no random number: with every V weight
 * at 1, V(x) = K = 4 everywhere, so eps = r + 0.95 * 4 - 4 and each V weight of the
 * pending visit becomes 1 + alpha * eps / K. */
START_TEST(timeout_by_hand)
{
    const cmac_layout_t *L = &direct.layout;
    const float x0[RLARM_INPUTS] = {2.6f, 0.0f, 1.0f, 0.0f};
    const float x1[RLARM_INPUTS] = {4.6f, 3.0f, -1.0f, 5.0f};
    float tau[RLARM_JOINTS];
    ck_assert_int_eq(agent_init(&a, L, &par, w, 1, 3u), AGENT_OK);
    for (uint32_t c = 0; c < L->size; c++)
        w[c * RLARM_FUNCS + RLARM_F_V] = 1.0f;
    agent_step(&a, x0, 0.0f, AGENT_GO, tau);
    uint32_t tiles[RLARM_CMAC_K];
    memcpy(tiles, a.tiles, sizeof tiles);
    const prng_t before = a.prng;
    agent_step(&a, x1, -10.0f, AGENT_TIMEOUT, NULL);
    ck_assert_mem_eq(&a.prng, &before, sizeof before);
    ck_assert_uint_eq(a.pending, 0u);
    const double eps = -10.0 + 0.95 * 4.0 - 4.0;
    for (int k = 0; k < RLARM_CMAC_K; k++)
        ck_assert_double_eq_tol(w[tiles[k] * RLARM_FUNCS + RLARM_F_V], 1.0 + 0.1 * eps / 4.0, 1e-6);
}
END_TEST

/* agent_reset drops the pending visit: the next step learns nothing. */
START_TEST(reset_forgets)
{
    const cmac_layout_t *L = &direct.layout;
    const float x[RLARM_INPUTS] = {2.6f, 0.0f, 1.0f, 0.0f};
    float tau[RLARM_JOINTS];
    ck_assert_int_eq(agent_init(&a, L, &par, w, 1, 3u), AGENT_OK);
    agent_step(&a, x, 0.0f, AGENT_GO, tau);
    memcpy(w_ref, w, sizeof(float) * cmac_weights(L));
    agent_reset(&a);
    agent_step(&a, x, 100.0f, AGENT_GO, tau);
    ck_assert_mem_eq(w, w_ref, sizeof(float) * cmac_weights(L));
    ck_assert_uint_eq(a.pending, 1u);
}
END_TEST

START_TEST(init_refuses)
{
    learner_params_t bad = par;
    bad.gamma = 2.0f;
    ck_assert_int_eq(agent_init(&a, &direct.layout, &bad, w, 1, 1u), AGENT_E_PARAMS);
    cmac_layout_t L = direct.layout;
    L.size = 0;
    ck_assert_int_eq(agent_init(&a, &L, &par, w, 1, 1u), AGENT_E_LAYOUT);
    L.size = RLARM_CMAC_CAPACITY + 1u;
    ck_assert_int_eq(agent_init(&a, &L, &par, w, 1, 1u), AGENT_E_LAYOUT);
}
END_TEST

/* ---- the learning controller against the trainer ------------------------------ */

/* What the trainer did, step by step: the state after each arm step, its event,
 * and the torques it asked for (the sampled ones; the arm saturates them). */
#define REC_MAX 20000
static struct {
    arm_state_t st[REC_MAX];
    rl_event_t ev[REC_MAX];
    double tau[REC_MAX][2];
    int n;
} rec;

static void recording_step(const scenario_t *s, arm_state_t *st, const double tau[2], int free_arm,
                           rl_event_t *ev)
{
    arm_step(s, st, tau, free_arm, ev);
    ck_assert_int_lt(rec.n, REC_MAX);
    rec.st[rec.n] = *st;
    rec.ev[rec.n] = *ev;
    rec.tau[rec.n][0] = tau[0];
    rec.tau[rec.n][1] = tau[1];
    rec.n++;
}

static void expect_tau(const float got[2], const double want[2])
{
    for (int j = 0; j < 2; j++) {
        const float t = (float)want[j];
        const float sat = t > 20.0f ? 20.0f : t < -20.0f ? -20.0f : t;
        ck_assert_float_eq(got[j], sat);
    }
}

/* Trials of the trainer (Case 2, direct, Section 8.1's start values; a step limit
 * of 8 so that timeouts happen too), their states and rewards then fed to
 * ctrl_learn_step of a controller built from the same start tables with the same
 * seed: every torque and, at the end, every weight bit-identical. The trainer's
 * starts come from a generator of the test, so that its agent's generator, like
 * the controller's, draws exploration noise only. */
START_TEST(ctrl_learn_equals_trainer)
{
    static trainer_t t;
    static ctab_t start_tab;
    static ctrl_instance_t c;
    static float ram[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
    scenario_t s = scn;
    s.max_steps = 8;
    ck_assert_int_eq(trainer_init(&t, &s, &direct, w, 21u, 1), AGENT_OK);
    t.step = recording_step;
    ctab_build(&start_tab, &direct.layout, w, (float)s.dt, CTRL_FMT_F32, CTAB_ALL);
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    ck_assert_int_eq(ctrl_init(&c, &start_tab.tab, &lim), CTRL_OK);
    ck_assert_int_eq(ctrl_learn_init(&c, &par, ram, 21u), CTRL_OK);
    ck_assert_mem_eq(ram, w, sizeof(float) * cmac_weights(&direct.layout));

    prng_t starts;
    prng_seed(&starts, 5u, 5u);
    train_stats_t st;
    memset(&st, 0, sizeof st);
    long steps = 0;
    for (int trial = 0; trial < 300; trial++) {
        arm_state_t s0;
        float x[RLARM_INPUTS], tau[RLARM_JOINTS];
        trainer_random_start(&s, &starts, &s0);
        rec.n = 0;
        (void)trainer_trial_from(&t, &s0, &st);
        trainer_input(&s0, x);
        ck_assert_uint_eq(ctrl_learn_step(&c, x, 0.0f, AGENT_GO, tau), 0u);
        expect_tau(tau, rec.tau[0]);
        for (int i = 0; i < rec.n; i++) {
            const int term = reward_terminal(rec.ev[i].kind);
            const int end = term ? AGENT_TERMINAL : i + 1 < s.max_steps ? AGENT_GO : AGENT_TIMEOUT;
            trainer_input(&rec.st[i], x);
            ck_assert_uint_eq(ctrl_learn_step(&c, x, reward_schedule(&rec.ev[i]), end, tau), 0u);
            if (end == AGENT_GO)
                expect_tau(tau, rec.tau[i + 1]);
            else
                ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
        }
        steps += rec.n;
    }
    ck_assert_uint_gt(st.timeouts, 5u);
    ck_assert_uint_gt(st.successes + st.obstacle_hits + st.limit_hits, 5u);
    ck_assert_int_gt(steps, 1000);
    ck_assert_mem_eq(ram, w, sizeof(float) * cmac_weights(&direct.layout));
    uint32_t moved = 0; /* and it did learn: V moved from its start value somewhere */
    for (uint32_t cell = 0; cell < direct.layout.size; cell++)
        moved += ram[cell * RLARM_FUNCS + RLARM_F_V] != start_tab.f32[RLARM_F_V][cell];
    ck_assert_uint_gt(moved, 100u);
}
END_TEST

Suite *agent_suite(void)
{
    Suite *s = suite_create("agent");
    TCase *c = tcase_create("core");
    tcase_add_checked_fixture(c, setup, NULL);
    tcase_set_timeout(c, 60);
    tcase_add_test(c, documented_order);
    tcase_add_test(c, terminal_by_hand);
    tcase_add_test(c, timeout_by_hand);
    tcase_add_test(c, reset_forgets);
    tcase_add_test(c, init_refuses);
    tcase_add_test(c, ctrl_learn_equals_trainer);
    suite_add_tcase(s, c);
    return s;
}
