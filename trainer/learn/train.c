/* train.c - the training loop of Section 8.2 (see train.h). */
#include "learn/train.h"

#include <math.h>
#include <string.h>
#include "rlarm_reward.h"
#include "sim/scenario_check.h"

#if RLARM_GOAL_INPUTS > 0 && RLARM_JOINTS != 2
#error "the goal preset is for the two-link arm"
#endif

#define CYCLE_VEL_LO (-12.0f)  /* rad/s: Q = 6 elements of 4 rad/s cover -12..12 */
#define VEL_WIDTH 4.0f
#define VEL_Q 6u

void preset_scale_joints(const scenario_t *s, learner_params_t *p)
{
    double huge[RLARM_JOINTS], lim[RLARM_JOINTS];
    for (int j = 0; j < RLARM_JOINTS; j++)
        huge[j] = HUGE_VAL;
    arm_saturate(s, huge, lim); /* each joint's torque limit */
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const float r = (float)(lim[j] / lim[0]);
        p->mu_max[j] = (float)lim[j];
        p->sigma_init[j] = p->sigma_init[0] * r;
        p->sigma_min[j] = p->sigma_min[0] * r;
        p->sigma_max[j] = p->sigma_max[0] * r;
        p->beta[j] = p->beta[0] * r * r;
    }
}

/* The layout of the joint columns in lo, width, q with the goal inputs' columns
 * (goal builds: goal_q elements each over PRESET_GOAL_SPAN from PRESET_GOAL_LO), in
 * size cells; size 0: direct in K prod(Q) cells, but three links hashed into
 * PRESET_3LINK_SIZE (4 x 12^3 x 6^3 = 1.5 M cells direct) and a goal layout direct
 * only when it fits in PRESET_GOAL_SIZE cells, else hashed into them. 0, or -1. */
static int layout_set(cmac_layout_t *L, float lo[RLARM_INPUTS], float width[RLARM_INPUTS],
                      uint32_t q[RLARM_INPUTS], uint32_t goal_q, uint32_t size)
{
    uint64_t direct = RLARM_CMAC_K;
    for (int i = RLARM_STATE; i < RLARM_INPUTS; i++) {
        lo[i] = PRESET_GOAL_LO;
        width[i] = PRESET_GOAL_SPAN / (float)goal_q;
        q[i] = goal_q;
    }
    for (int i = 0; i < RLARM_INPUTS; i++)
        direct *= q[i];
    if (size == 0u)
        size = RLARM_JOINTS > 2                                          ? PRESET_3LINK_SIZE
               : RLARM_GOAL_INPUTS > 0 && direct > PRESET_GOAL_SIZE ? PRESET_GOAL_SIZE
                                                                     : (uint32_t)direct;
    return cmac_layout_init(L, lo, width, q, size) == CMAC_OK ? 0 : -1;
}

int preset_get(const char *name, const scenario_t *s, uint32_t size, preset_t *p)
{
    float pos_width;
    uint32_t pos_q, joints = 2u;
    /* the goal build has the goal preset only (Case 2's joint inputs), the others not it */
    const int case2 = RLARM_GOAL_INPUTS > 0 ? strcmp(name, PRESET_GOAL) == 0
                                            : strcmp(name, "case2") == 0;
    if (RLARM_GOAL_INPUTS == 0 && strcmp(name, "case1") == 0) {
        pos_width = 1.0f; /* resolution 0.25 rad */
        pos_q = 6u;
    } else if (case2 || (RLARM_GOAL_INPUTS == 0 && strcmp(name, PRESET_3LINK) == 0)) {
        pos_width = 0.5f; /* resolution 0.125 rad */
        pos_q = 12u;
        joints = strcmp(name, PRESET_3LINK) == 0 ? 3u : 2u;
    } else {
        return -1;
    }
    if (joints != RLARM_JOINTS)
        return -1; /* a preset for another build */
    float lo[RLARM_INPUTS], width[RLARM_INPUTS];
    uint32_t q[RLARM_INPUTS];
    for (int j = 0; j < RLARM_JOINTS; j++) {
        lo[2 * j] = (float)s->th_min[j];
        width[2 * j] = pos_width;
        q[2 * j] = pos_q;
        lo[2 * j + 1] = CYCLE_VEL_LO;
        width[2 * j + 1] = VEL_WIDTH;
        q[2 * j + 1] = VEL_Q;
    }
    if (layout_set(&p->layout, lo, width, q, PRESET_GOAL_Q, size) != 0)
        return -1;
    memset(&p->goal, 0, sizeof p->goal);
#if RLARM_GOAL_INPUTS > 0
    p->goal.enc = GOAL_ENC_ERROR;
    p->goal.link[0] = (float)ARM_L1;
    p->goal.link[1] = (float)ARM_L2;
#endif
    memset(p->name, 0, sizeof p->name);
    strncpy(p->name, name, sizeof p->name - 1);
    learner_default_params(&p->params);
    preset_scale_joints(s, &p->params);
    return 0;
}

#if RLARM_GOAL_INPUTS > 0
int preset_goal_inputs(preset_t *p, uint32_t enc, uint32_t q, uint32_t size)
{
    float lo[RLARM_INPUTS], width[RLARM_INPUTS];
    uint32_t qs[RLARM_INPUTS];
    if ((enc != GOAL_ENC_ERROR && enc != GOAL_ENC_ABS) || q < 1u || q > PRESET_GOAL_MAX_Q)
        return -1;
    memcpy(lo, p->layout.lo, sizeof lo);
    memcpy(width, p->layout.width, sizeof width);
    memcpy(qs, p->layout.q, sizeof qs);
    if (layout_set(&p->layout, lo, width, qs, q, size) != 0)
        return -1;
    p->goal.enc = enc;
    return 0;
}
#endif

int trainer_init(trainer_t *t, const scenario_t *s, const preset_t *p, float *w, uint64_t seed,
                 int init)
{
    t->scn = s;
    t->step = arm_step;
#if RLARM_GOAL_INPUTS > 0
    t->goal = p->goal;
    t->trial = *s;
#endif
    return agent_init(&t->agent, &p->layout, &p->params, w, init, seed);
}

void trainer_input(const arm_state_t *s, float x[RLARM_INPUTS])
{
    for (int j = 0; j < RLARM_JOINTS; j++) {
        x[2 * j] = (float)s->th[j];
        x[2 * j + 1] = (float)s->thd[j];
    }
}

void trainer_observe(const goal_geom_t *goal, const double dest[2], const arm_state_t *s,
                     float x[RLARM_INPUTS])
{
    trainer_input(s, x);
#if RLARM_GOAL_INPUTS > 0
    const float d[2] = {(float)dest[0], (float)dest[1]};
    goal_inputs(goal, d, x);
#else
    (void)goal;
    (void)dest;
#endif
}

/* Uniform double in [lo, hi) from 32 random bits. */
static double uniform_in(prng_t *g, double lo, double hi)
{
    return lo + (hi - lo) * ((double)prng_u32(g) * (1.0 / 4294967296.0));
}

void trainer_random_start(const scenario_t *s, prng_t *g, arm_state_t *st)
{
    do {
        for (int j = 0; j < RLARM_JOINTS; j++)
            st->th[j] = uniform_in(g, s->th_min[j], s->th_max[j]);
    } while (!arm_start_ok(s, st->th));
    for (int j = 0; j < RLARM_JOINTS; j++)
        st->thd[j] = 0.0;
}

#if RLARM_GOAL_INPUTS > 0
void trainer_random_dest(const scenario_t *s, prng_t *g, double dest[2])
{
    double th[RLARM_JOINTS], p[RLARM_JOINTS + 1][2];
    rl_event_t ev;
    do {
        for (int j = 0; j < RLARM_JOINTS; j++)
            th[j] = uniform_in(g, s->th_min[j], s->th_max[j]);
        arm_points(s, th, p);
    } while (arm_collides(s, th, &ev) || !scn_dest_clear(s, p[RLARM_JOINTS]));
    dest[0] = p[RLARM_JOINTS][0];
    dest[1] = p[RLARM_JOINTS][1];
}
#endif

double trainer_speed(const arm_state_t *s)
{
    double v = 0.0;
    for (int j = 0; j < RLARM_JOINTS; j++)
        v += fabs(s->thd[j]);
    return v;
}

/* The task of t's current trial: the scenario, or (goal builds) it with the
 * trial's destination. */
static const scenario_t *trial_task(const trainer_t *t)
{
#if RLARM_GOAL_INPUTS > 0
    return &t->trial;
#else
    return t->scn;
#endif
}

/* The goal inputs' geometry of t (NULL without goal inputs). */
static const goal_geom_t *trial_goal(const trainer_t *t)
{
#if RLARM_GOAL_INPUTS > 0
    return &t->goal;
#else
    (void)t;
    return NULL;
#endif
}

rl_event_kind_t trainer_trial(trainer_t *t, train_stats_t *st)
{
    arm_state_t arm;
#if RLARM_GOAL_INPUTS > 0
    trainer_random_dest(t->scn, &t->agent.prng, t->trial.dest);
#endif
    trainer_random_start(trial_task(t), &t->agent.prng, &arm);
    return trainer_trial_from(t, &arm, st);
}

/* agent_step as a trainer_learn_fn. */
static int agent_learn(void *ctx, const float *x, float r, int end, float *tau)
{
    agent_step(ctx, x, r, end, tau);
    return 0;
}

rl_event_kind_t trainer_trial_from(trainer_t *t, const arm_state_t *start, train_stats_t *st)
{
    rl_event_kind_t end;
    agent_reset(&t->agent);
    (void)trainer_episode(trial_task(t), trial_goal(t), t->step, start, agent_learn, &t->agent,
                          st, &end);
    return end;
}

int trainer_episode(const scenario_t *s, const goal_geom_t *goal, trainer_step_fn step_fn,
                    const arm_state_t *start, trainer_learn_fn learn, void *ctx,
                    train_stats_t *st, rl_event_kind_t *out)
{
    arm_state_t arm = *start;
    float x[RLARM_INPUTS], tau[RLARM_JOINTS];
    double ret = 0.0;
    rl_event_kind_t end = RL_EV_NONE;
    int rc;

    *out = RL_EV_NONE;
    trainer_observe(goal, s->dest, &arm, x);
    st->trials++;
    if ((rc = learn(ctx, x, 0.0f, AGENT_GO, tau)) != 0)
        return rc;
    for (int step = 0; step < s->max_steps; step++) {
        double torque[RLARM_JOINTS];
        for (int j = 0; j < RLARM_JOINTS; j++)
            torque[j] = tau[j];
        rl_event_t ev;
        step_fn(s, &arm, torque, 0, &ev);
        const float r = reward_schedule(&ev);
        const int terminal = reward_terminal(ev.kind);
        trainer_observe(goal, s->dest, &arm, x);
        rc = learn(ctx, x, r,
                   terminal ? AGENT_TERMINAL : step + 1 < s->max_steps ? AGENT_GO : AGENT_TIMEOUT,
                   tau);
        if (rc != 0)
            return rc;
        st->steps++;
        ret += (double)r;
        if (ev.kind == RL_EV_NONE && r < 0.0f)
            st->speed_penalties++;
        if (terminal) {
            end = ev.kind;
            break;
        }
    }
    switch (end) {
    case RL_EV_SUCCESS:
        st->successes++;
        break;
    case RL_EV_OBSTACLE:
        st->obstacle_hits++;
        break;
    case RL_EV_LIMIT:
        st->limit_hits++;
        break;
    default:
        st->timeouts++;
        break;
    }
    if (end == RL_EV_SUCCESS)
        st->arrival_speed_sum += trainer_speed(&arm);
    st->return_sum += ret;
    *out = end;
    return 0;
}

void trainer_cycle(trainer_t *t, uint32_t n, train_stats_t *st)
{
    for (uint32_t i = 0; i < n; i++)
        (void)trainer_trial(t, st);
}
