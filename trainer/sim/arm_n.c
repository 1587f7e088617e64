/*
 * arm_n.c - arm.h's functions for builds with more than two joints: the
 * scenario's n-link arm (sim/nlink.h, rigid), every link against every obstacle
 * and every joint's limit, checked in time order with no link point moving more
 * than check_step between two checks (as arm.c does for two links).
 */
#include "sim/arm.h"

#include <math.h>
#include "sim/geom.h"
#include "sim/nlink.h"
#include "sim/trig.h"

#define J RLARM_JOINTS

/* sin/cos of every absolute link angle: what the checks need. */
typedef struct {
    double sp[NLINK_MAX], cp[NLINK_MAX];
} nl_trig_t;

static void trig_of(const double th[J], nl_trig_t *t)
{
    double phi = 0.0;
    for (int k = 0; k < J; k++) {
        phi = k == 0 ? th[0] : phi - th[k];
        trig_sincos(phi, &t->sp[k], &t->cp[k]);
    }
}

static void dyn_of(const scenario_t *s, nlink_dyn_t *d)
{
    nlink_prepare(&s->links, d);
}

void arm_points(const scenario_t *s, const double th[J], double p[J + 1][2])
{
    nlink_dyn_t d;
    nl_trig_t t;
    double q[NLINK_MAX + 1][2];
    dyn_of(s, &d);
    trig_of(th, &t);
    nlink_points_sc(&d, t.sp, t.cp, q);
    for (int k = 0; k <= J; k++) {
        p[k][0] = q[k][0];
        p[k][1] = q[k][1];
    }
}

/* Limits first (joint 0, 1, ...), then obstacles (link 0 against all, then link
 * 1, ...), as arm.c. Written as !(inside) so that a NaN angle counts as a limit. */
static rl_event_kind_t collides_trig(const scenario_t *s, const nlink_dyn_t *d,
                                     const double th[J], const nl_trig_t *t, int *joint)
{
    for (int j = 0; j < J; j++) {
        if (!(th[j] > s->th_min[j] && th[j] < s->th_max[j])) {
            *joint = j;
            return RL_EV_LIMIT;
        }
    }
    double p[NLINK_MAX + 1][2];
    nlink_points_sc(d, t->sp, t->cp, p);
    for (int l = 0; l < J; l++) {
        for (int k = 0; k < s->n_obstacles; k++) {
            if (geom_seg_hits_rect(p[l], p[l + 1], &s->obs[k])) {
                *joint = l;
                return RL_EV_OBSTACLE;
            }
        }
    }
    return RL_EV_NONE;
}

int arm_collides(const scenario_t *s, const double th[J], rl_event_t *ev)
{
    nlink_dyn_t d;
    nl_trig_t t;
    int joint = 0;
    dyn_of(s, &d);
    trig_of(th, &t);
    ev->kind = collides_trig(s, &d, th, &t, &joint);
    ev->joint = joint;
    return ev->kind != RL_EV_NONE;
}

static int at_dest_trig(const scenario_t *s, const nlink_dyn_t *d, const nl_trig_t *t)
{
    double p[NLINK_MAX + 1][2];
    nlink_points_sc(d, t->sp, t->cp, p);
    double dx = p[J][0] - s->dest[0], dy = p[J][1] - s->dest[1];
    return dx * dx + dy * dy < s->tol * s->tol;
}

int arm_at_dest(const scenario_t *s, const double th[J])
{
    nlink_dyn_t d;
    nl_trig_t t;
    dyn_of(s, &d);
    trig_of(th, &t);
    return at_dest_trig(s, &d, &t);
}

int arm_start_ok(const scenario_t *s, const double th[J])
{
    rl_event_t ev;
    return !arm_collides(s, th, &ev) && !arm_at_dest(s, th);
}

void arm_saturate(const scenario_t *s, const double tau[J], double out[J])
{
    for (int j = 0; j < J; j++) {
        const double m = s->links.tau_max[j];
        out[j] = tau[j] != tau[j] ? 0.0 : tau[j] > m ? m : (tau[j] < -m ? -m : tau[j]);
    }
}

static double speed(const arm_state_t *x)
{
    double v = 0.0;
    for (int j = 0; j < J; j++)
        v += fabs(x->thd[j]);
    return v;
}

/* The event at one checked configuration: a collision beats success there;
 * success also needs sum_j |thd_j| <= arrive_speed. */
static rl_event_kind_t event_at(const scenario_t *s, const nlink_dyn_t *d, const arm_state_t *x,
                                const nl_trig_t *t, int *joint)
{
    rl_event_kind_t k = collides_trig(s, d, x->th, t, joint);
    if (k == RL_EV_NONE && speed(x) <= s->arrive_speed && at_dest_trig(s, d, t))
        k = RL_EV_SUCCESS;
    return k;
}

/* Ends the step on event kind found at x; last is the last event-free configuration. */
static void finish(arm_state_t *st, const arm_state_t *x, const arm_state_t *last,
                   rl_event_kind_t kind, int joint, rl_event_t *ev)
{
    *st = kind == RL_EV_SUCCESS ? *x : *last;
    ev->kind = kind;
    ev->joint = kind == RL_EV_SUCCESS ? 0 : joint;
    for (int j = 0; j < J; j++)
        ev->thd[j] = (float)st->thd[j];
}

/* How far any point of link k can move between configurations a and b and the
 * configurations linearly interpolated between them (phi is linear in theta):
 * at most b[k] = sum_{i <= k} l_i |dphi_i|. */
static void motion_bounds(const nlink_dyn_t *d, const arm_state_t *a, const arm_state_t *b,
                          double bound[J])
{
    double dphi = 0.0, acc = 0.0;
    for (int k = 0; k < J; k++) {
        const double dth = b->th[k] - a->th[k];
        dphi = k == 0 ? dth : dphi - dth;
        acc += d->l[k] * fabs(dphi);
        bound[k] = acc;
    }
}

/* 1 when no configuration after prev (trig tp) up to cur can hold an event (see
 * arm.c's sweep_clear): each link k starts outside every obstacle grown by its
 * bound b[k], the tip farther than tol + b[J-1] from D, and cur inside the limits. */
static int sweep_clear(const scenario_t *s, const nlink_dyn_t *d, const arm_state_t *cur,
                       const nl_trig_t *tp, const double b[J])
{
    double p[NLINK_MAX + 1][2];
    for (int j = 0; j < J; j++)
        if (!(cur->th[j] > s->th_min[j] && cur->th[j] < s->th_max[j]))
            return 0;
    nlink_points_sc(d, tp->sp, tp->cp, p);
    double dx = p[J][0] - s->dest[0], dy = p[J][1] - s->dest[1], reach = s->tol + b[J - 1];
    if (dx * dx + dy * dy <= reach * reach)
        return 0;
    for (int k = 0; k < s->n_obstacles; k++)
        for (int l = 0; l < J; l++) {
            scn_rect_t g = geom_grown(&s->obs[k], b[l]);
            if (geom_seg_hits_rect(p[l], p[l + 1], &g))
                return 0;
        }
    return 1;
}

/* Checks the substep prev -> cur at evenly spaced interpolated configurations, in
 * time order. 1 when an event ended the step (then *st and *ev are set), else 0. */
static int check_substep(const scenario_t *s, const nlink_dyn_t *d, const arm_state_t *prev,
                         const arm_state_t *cur, const nl_trig_t *tp, const nl_trig_t *tc,
                         arm_state_t *st, rl_event_t *ev)
{
    double b[J];
    motion_bounds(d, prev, cur, b);
    int n = geom_checks(s, b[J - 1]);
    if (n > 1 && sweep_clear(s, d, cur, tp, b))
        n = 1;
    arm_state_t last = *prev, x;
    int joint = 0;
    for (int i = 1; i < n; i++) {
        double f = (double)i / (double)n;
        nl_trig_t t;
        for (int j = 0; j < J; j++) {
            x.th[j] = prev->th[j] + f * (cur->th[j] - prev->th[j]);
            x.thd[j] = prev->thd[j] + f * (cur->thd[j] - prev->thd[j]);
        }
        trig_of(x.th, &t);
        rl_event_kind_t k = event_at(s, d, &x, &t, &joint);
        if (k != RL_EV_NONE) {
            finish(st, &x, &last, k, joint, ev);
            return 1;
        }
        last = x;
    }
    rl_event_kind_t k = event_at(s, d, cur, tc, &joint);
    if (k != RL_EV_NONE) {
        finish(st, cur, &last, k, joint, ev);
        return 1;
    }
    return 0;
}

void arm_step(const scenario_t *s, arm_state_t *st, const double tau[J], int free_arm,
              rl_event_t *ev)
{
    double ts[J], tn[NLINK_MAX] = {0.0};
    nlink_dyn_t d;
    nl_trig_t t0, t1;
    arm_saturate(s, tau, ts);
    for (int j = 0; j < J; j++)
        tn[j] = ts[j];
    dyn_of(s, &d);
    int n_sub = (int)(s->dt / s->substep + 0.5); /* a whole number (scn_validate) */
    arm_state_t cur = *st;
    trig_of(cur.th, &t0);
    for (int k = 0; k < n_sub; k++) {
        arm_state_t prev = cur;
        nlink_state_t x = {{0.0}, {0.0}};
        for (int j = 0; j < J; j++) {
            x.th[j] = cur.th[j];
            x.thd[j] = cur.thd[j];
        }
        nlink_rk4(&d, &x, tn, s->substep);
        for (int j = 0; j < J; j++) {
            cur.th[j] = x.th[j];
            cur.thd[j] = x.thd[j];
        }
        trig_of(cur.th, &t1);
        if (!free_arm && check_substep(s, &d, &prev, &cur, &t0, &t1, st, ev))
            return;
        t0 = t1;
    }
    *st = cur;
    ev->kind = RL_EV_NONE;
    ev->joint = 0;
    for (int j = 0; j < J; j++)
        ev->thd[j] = (float)cur.thd[j];
}
