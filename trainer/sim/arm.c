/*
 * arm.c - dynamics, RK4, kinematics and the per-step event checks of the
 * two-link arm (see arm.h and PAPER-NOTES for the frame and both models).
 *
 * arm_step is the training hot path (tens of millions of calls): sin/cos of theta1
 * and theta2 are taken once per control step, at its start (trig_sincos: the same
 * bits on every machine); every later configuration of the step (RK4's stages, the
 * substeps' ends, the interpolated checks) gets its trig from there by the addition
 * formula with the small angle step's sine and cosine (trig_shift), and
 * sin(theta1 - theta2) comes by the addition formula too. The trig of a substep's
 * end state is shared by its collision check and by the next substep's first stage.
 * In front of the checks, a clearance map of the joint box (clear_by_map) skips the
 * substeps that no check could stop: most of them.
 */
#include "sim/arm.h"

#include <math.h>
#include <string.h>
#include "sim/geom.h"
#include "sim/trig.h"

/* Appendix A.2, exactly as printed. */
static const double M11 = ARM_M1 * ARM_L1 * ARM_L1 / 6.0 + 0.5 * ARM_M2 * ARM_L1 * ARM_L1 +
                          0.5 * ARM_M3 * ARM_L1 * ARM_L1 + 0.5 * ARM_M4 * ARM_L1 * ARM_L1;
static const double M12 = 0.5 * (0.5 * ARM_M2 * ARM_L1 * ARM_L2 + ARM_M3 * ARM_L1 * ARM_L2 -
                                 ARM_M4 * ARM_L1 * ARM_L3);
static const double M22 = ARM_M2 * ARM_L2 * ARM_L2 / 6.0 + 0.5 * ARM_M3 * ARM_L2 * ARM_L2 +
                          0.5 * ARM_M4 * ARM_L3 * ARM_L3;
static const double N1 = ARM_L1 * ARM_G * (0.5 * ARM_M1 + ARM_M2 + ARM_M3 + ARM_M4);
static const double N2 = ARM_L2 * ARM_G * (0.5 * ARM_M2 + ARM_M3) - ARM_M4 * ARM_L3 * ARM_G;

/* sin/cos of both joint angles: everything the dynamics and kinematics need. */
typedef struct {
    double s1, c1, s2, c2;
} arm_trig_t;

static void trig_of(const double th[2], arm_trig_t *t)
{
    trig_sincos(th[0], &t->s1, &t->c1);
    trig_sincos(th[1], &t->s2, &t->c2);
}

/* The trig of th + d from t, the trig of th, by the addition formula: the sine and
 * cosine of the small step d come from the kernel alone, with no argument
 * reduction (a step of at most pi/4, which RK4's stages and the interpolated
 * checks stay far below at any speed the arm reaches); a larger step, or NaN,
 * takes the full trig_of of th + d. out may be t. */
static RLARM_ALWAYS_INLINE void trig_shift(const arm_trig_t *t, const double th[2], const double d[2],
                              arm_trig_t *out)
{
    static const double pio4 = 7.85398163397448309616e-01;
    if (!(fabs(d[0]) <= pio4 && fabs(d[1]) <= pio4)) {
        const double x[2] = {th[0] + d[0], th[1] + d[1]};
        trig_of(x, out);
        return;
    }
    /* the two joints as one loop: the same operations on both, which the compiler
     * can pair in vector lanes */
    double sd[2], cd[2];
    for (int j = 0; j < 2; j++)
        trig_kernel(d[j], &sd[j], &cd[j]);
    const arm_trig_t a = *t;
    out->s1 = a.s1 * cd[0] + a.c1 * sd[0];
    out->c1 = a.c1 * cd[0] - a.s1 * sd[0];
    out->s2 = a.s2 * cd[1] + a.c2 * sd[1];
    out->c2 = a.c2 * cd[1] - a.s2 * sd[1];
}

/* sin(theta1 - theta2) by the addition formula: no third sin call. */
static double sin12(const arm_trig_t *t)
{
    return t->s1 * t->c2 - t->c1 * t->s2;
}

/* Eqs. 16-17 with the gravity terms' sign fixed (PAPER-NOTES): 2 M thdd = (A, B),
 * M = [m11, m12 c2; m12 c2, m22]. One division: eq. 17's denominator is eq. 16's
 * negated. */
static inline void accel_paper(const arm_trig_t *t, const double thd[2],
                               const double tau[2], double acc[2])
{
    double s12 = sin12(t);
    double mc = M12 * t->c2;
    double a = tau[0] - N1 * t->s1 - N2 * s12 + 2.0 * M12 * thd[1] * thd[1] * t->s2;
    double b = tau[1] + N2 * s12;
    double inv = 0.5 / (M11 * M22 - mc * mc);
    acc[0] = (M22 * a - mc * b) * inv;
    acc[1] = (M11 * b - mc * a) * inv;
}

/* The rigid arm of PAPER-NOTES: D thdd + h(th, thd) + g(th) = tau, solved by Cramer. */
static inline void accel_rigid(const arm_trig_t *t, const double thd[2],
                               const double tau[2], double acc[2])
{
    double s12 = sin12(t);
    double mc = M12 * t->c2;
    double ms = M12 * t->s2;
    double d11 = 2.0 * (M11 + 2.0 * mc + M22);
    double d12 = -2.0 * (mc + M22);
    double d22 = 2.0 * M22;
    double r1 = tau[0] + 4.0 * ms * thd[0] * thd[1] - 2.0 * ms * thd[1] * thd[1] - N1 * t->s1 -
                N2 * s12;
    double r2 = tau[1] - 2.0 * ms * thd[0] * thd[0] + N2 * s12;
    double inv = 1.0 / (d11 * d22 - d12 * d12);
    acc[0] = (d22 * r1 - d12 * r2) * inv;
    acc[1] = (d11 * r2 - d12 * r1) * inv;
}

static inline void accel_trig(arm_model_t model, const arm_trig_t *t, const double thd[2],
                              const double tau[2], double acc[2])
{
    if (model == ARM_MODEL_RIGID)
        accel_rigid(t, thd, tau, acc);
    else
        accel_paper(t, thd, tau, acc);
}

void arm_accel(arm_model_t model, const arm_state_t *s, const double tau[2], double acc[2])
{
    arm_trig_t t;
    trig_of(s->th, &t);
    accel_trig(model, &t, s->thd, tau, acc);
}

double arm_energy(arm_model_t model, const arm_state_t *s)
{
    double c2 = cos(s->th[1]);
    double v = -N1 * cos(s->th[0]) - N2 * cos(s->th[0] - s->th[1]); /* A.2's V */
    double a = s->thd[0];
    /* paper: thd^T M thd (eq. 13) with th2dot; rigid: the same form in phidot. */
    double b = model == ARM_MODEL_RIGID ? s->thd[0] - s->thd[1] : s->thd[1];
    return M11 * a * a + 2.0 * M12 * c2 * a * b + M22 * b * b + v;
}

/* One RK4 step from *st, whose trig is *t0. The stages' trig is t0 shifted by
 * their angle steps (trig_shift); the end's is trig_end's. Inlined where the model
 * is a constant, so that no stage tests it. */
static RLARM_ALWAYS_INLINE void rk4_trig(arm_model_t model, arm_state_t *st, const double tau[2],
                                         double h, const arm_trig_t *t0)
{
    double k1[2], k2[2], k3[2], k4[2], d[2], v2[2], v3[2], v4[2];
    double hh = 0.5 * h;
    arm_trig_t t;

    accel_trig(model, t0, st->thd, tau, k1);
    for (int j = 0; j < 2; j++) {
        d[j] = hh * st->thd[j];
        v2[j] = st->thd[j] + hh * k1[j];
    }
    trig_shift(t0, st->th, d, &t);
    accel_trig(model, &t, v2, tau, k2);
    for (int j = 0; j < 2; j++) {
        d[j] = hh * v2[j];
        v3[j] = st->thd[j] + hh * k2[j];
    }
    trig_shift(t0, st->th, d, &t);
    accel_trig(model, &t, v3, tau, k3);
    for (int j = 0; j < 2; j++) {
        d[j] = h * v3[j];
        v4[j] = st->thd[j] + h * k3[j];
    }
    trig_shift(t0, st->th, d, &t);
    accel_trig(model, &t, v4, tau, k4);
    for (int j = 0; j < 2; j++) {
        st->th[j] += h / 6.0 * (st->thd[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
        st->thd[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}

/* The trig of cur's angles from tp, that of prev's: tp shifted by the step as
 * stored. */
static RLARM_ALWAYS_INLINE void trig_end(const arm_trig_t *tp, const arm_state_t *prev,
                                         const arm_state_t *cur, arm_trig_t *tc)
{
    const double d[2] = {cur->th[0] - prev->th[0], cur->th[1] - prev->th[1]};
    trig_shift(tp, prev->th, d, tc);
}

void arm_rk4(arm_model_t model, arm_state_t *s, const double tau[2], double h)
{
    arm_trig_t t0;
    trig_of(s->th, &t0);
    rk4_trig(model, s, tau, h, &t0);
}

/* Elbow and tip from the trig of the joint angles (phi = th1 - th2). */
static void fk_trig(const arm_trig_t *t, double elbow[2], double tip[2])
{
    double sphi = t->s1 * t->c2 - t->c1 * t->s2;
    double cphi = t->c1 * t->c2 + t->s1 * t->s2;
    elbow[0] = ARM_L1 * t->s1;
    elbow[1] = -ARM_L1 * t->c1;
    tip[0] = elbow[0] + ARM_L2 * sphi;
    tip[1] = elbow[1] - ARM_L2 * cphi;
}

void arm_fk(const double th[2], double elbow[2], double tip[2])
{
    arm_trig_t t;
    trig_of(th, &t);
    fk_trig(&t, elbow, tip);
}

int arm_ik(const scenario_t *s, const double p[2], double sol[2][2])
{
    static const double two_pi = 6.28318530717958647692;
    double r2 = p[0] * p[0] + p[1] * p[1];
    /* |tip|^2 = l1^2 + l2^2 + 2 l1 l2 cos th2 (law of cosines, phi = th1 - th2). */
    double c2 = (r2 - ARM_L1 * ARM_L1 - ARM_L2 * ARM_L2) / (2.0 * ARM_L1 * ARM_L2);
    if (!(c2 >= -1.0 && c2 <= 1.0))
        return -1;
    double psi = atan2(p[0], -p[1]); /* the tip's angle from the downward vertical */
    int inside = 0;
    for (int k = 0; k < 2; k++) {
        double th2 = k == 0 ? -acos(c2) : acos(c2);
        /* seen from link 1, the tip lies atan2(l2 sin th2, l1 + l2 cos th2) clockwise */
        double th1 = psi + atan2(ARM_L2 * sin(th2), ARM_L1 + ARM_L2 * c2);
        /* the 2 pi window starting at the lower limit holds the whole joint range */
        th1 -= two_pi * floor((th1 - s->th_min[0]) / two_pi);
        sol[k][0] = th1;
        sol[k][1] = th2;
        inside += th1 > s->th_min[0] && th1 < s->th_max[0] && th2 > s->th_min[1] &&
                  th2 < s->th_max[1];
    }
    return inside;
}

static const double shoulder[2] = {0.0, 0.0};

/* Limits first (joint 0, then 1), then obstacles (link 0 against all, then link 1),
 * for configuration th with that elbow and tip. Written as !(inside) so that a NaN
 * angle counts as a limit. */
static rl_event_kind_t collides_at(const scenario_t *s, const double th[2],
                                   const double elbow[2], const double tip[2], int *joint)
{
    for (int j = 0; j < 2; j++) {
        if (!(th[j] > s->th_min[j] && th[j] < s->th_max[j])) {
            *joint = j;
            return RL_EV_LIMIT;
        }
    }
    const geom_seg_t l1 = geom_seg_of(shoulder, elbow), l2 = geom_seg_of(elbow, tip);
    for (int k = 0; k < s->n_obstacles; k++) {
        if (geom_seg_hits(&l1, &s->obs[k])) {
            *joint = 0;
            return RL_EV_OBSTACLE;
        }
    }
    for (int k = 0; k < s->n_obstacles; k++) {
        if (geom_seg_hits(&l2, &s->obs[k])) {
            *joint = 1;
            return RL_EV_OBSTACLE;
        }
    }
    return RL_EV_NONE;
}

int arm_collides(const scenario_t *s, const double th[2], rl_event_t *ev)
{
    double elbow[2], tip[2];
    int joint = 0;
    arm_fk(th, elbow, tip);
    ev->kind = collides_at(s, th, elbow, tip, &joint);
    ev->joint = joint;
    return ev->kind != RL_EV_NONE;
}

static int tip_at_dest(const scenario_t *s, const double tip[2])
{
    double dx = tip[0] - s->dest[0], dy = tip[1] - s->dest[1];
    return dx * dx + dy * dy < s->tol * s->tol;
}

int arm_at_dest(const scenario_t *s, const double th[2])
{
    double elbow[2], tip[2];
    arm_fk(th, elbow, tip);
    return tip_at_dest(s, tip);
}

int arm_start_ok(const scenario_t *s, const double th[2])
{
    rl_event_t ev;
    return !arm_collides(s, th, &ev) && !arm_at_dest(s, th);
}

void arm_saturate(const scenario_t *s, const double tau[2], double out[2])
{
    const double m = s->torque_max;
    for (int j = 0; j < 2; j++)
        out[j] = tau[j] != tau[j] ? 0.0 : tau[j] > m ? m : (tau[j] < -m ? -m : tau[j]);
}

/* The event at one checked configuration: a collision beats success there. Success
 * also needs the joints slow enough (arrive_speed; Section 9.3's weakness): a faster
 * pass through D is no event and the trial goes on. */
static rl_event_kind_t event_at(const scenario_t *s, const arm_state_t *x, const arm_trig_t *t,
                                int *joint)
{
    double elbow[2], tip[2];
    fk_trig(t, elbow, tip);
    rl_event_kind_t k = collides_at(s, x->th, elbow, tip, joint);
    if (k == RL_EV_NONE && fabs(x->thd[0]) + fabs(x->thd[1]) <= s->arrive_speed &&
        tip_at_dest(s, tip))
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
    ev->thd[0] = (float)st->thd[0];
    ev->thd[1] = (float)st->thd[1];
}

/* How far any point of either link can move between configurations a and b and
 * the configurations linearly interpolated between them: the elbow (and every
 * point of link 1) at most l1 |dth1|, the tip (and every point of link 2) at most
 * l1 |dth1| + l2 |dphi|, phi = th1 - th2. */
static void motion_bounds(const arm_state_t *a, const arm_state_t *b, double *b_link1,
                          double *b_link2)
{
    double d1 = b->th[0] - a->th[0];
    double dphi = d1 - (b->th[1] - a->th[1]);
    *b_link1 = ARM_L1 * fabs(d1);
    *b_link2 = *b_link1 + ARM_L2 * fabs(dphi);
}

/* 1 when no tip within b of tip can come within tol of D. */
static int dest_clear(const scenario_t *s, const double tip[2], double b)
{
    double dx = tip[0] - s->dest[0], dy = tip[1] - s->dest[1], reach = s->tol + b;
    return dx * dx + dy * dy > reach * reach;
}

/* 1 when no point of link 1 that moves at most b1 and no point of link 2 that moves
 * at most b2 from the configuration of elbow and tip can touch an obstacle: a point
 * that moves at most b can only enter an obstacle if it starts inside the obstacle
 * grown by b. */
static int obstacles_clear(const scenario_t *s, const double elbow[2], const double tip[2],
                           double b1, double b2)
{
    const geom_seg_t l1 = geom_seg_of(shoulder, elbow), l2 = geom_seg_of(elbow, tip);
    for (int k = 0; k < s->n_obstacles; k++) {
        scn_rect_t g1 = geom_grown(&s->obs[k], b1), g2 = geom_grown(&s->obs[k], b2);
        if (geom_seg_hits(&l1, &g1) || geom_seg_hits(&l2, &g2))
            return 0;
    }
    return 1;
}

/* 1 when no link point and no tip that moves at most b1 (link 1) and b2 (link 2,
 * tip) from the configuration of trig t can touch an obstacle or come within tol of D. */
static int reach_clear(const scenario_t *s, const arm_trig_t *t, double b1, double b2)
{
    double elbow[2], tip[2];
    fk_trig(t, elbow, tip);
    return dest_clear(s, tip, b2) && obstacles_clear(s, elbow, tip, b1, b2);
}

/* 1 when no configuration after prev (trig tp) up to cur can hold an event, so the
 * interpolated checks and the one at cur would all pass and can be skipped
 * (reach_clear from prev with the motion's bounds). Joint limits: the joint box is
 * convex, so cur inside it keeps every interpolated configuration inside. (A limit
 * at cur must still be interpolated: the last free configuration before it is then
 * just before cur.) */
static int sweep_clear(const scenario_t *s, const arm_state_t *cur, const arm_trig_t *tp,
                       double b1, double b2)
{
    for (int j = 0; j < 2; j++)
        if (!(cur->th[j] > s->th_min[j] && cur->th[j] < s->th_max[j]))
            return 0;
    return reach_clear(s, tp, b1, b2);
}

/* The clearance map: an exact broad phase in front of the checks of a substep.
 * The joint box is cut into CLEAR_N x CLEAR_N cells; a cell of level k > 0 holds
 * no collision within clear_margin[k] rad (in each joint) of itself: both joints
 * strictly inside their limits, no link touching an obstacle. A substep that ends in
 * a cell of level k with neither joint moved more than clear_margin[k] has all its
 * configurations, the interpolated checks' too, within that margin of its end: no
 * check could find a collision. Arrival is ruled out per substep instead (the tip
 * at its start farther than tol + the motion's bound from D), so that the map does
 * not depend on D: the goal preset draws a new D every trial, and a map keyed on D
 * would start again every trial (measured: 25% slower training). With both, every
 * check would pass, so none is made, and nothing they could find changes. A cell's
 * level is worked out when a substep first ends in it (obstacles_clear at its centre
 * with the bounds of the whole grown cell, plus 1e-9 for rounding: the checks' trig
 * is within about 1e-15 of the true one); the map starts again empty when the
 * scenario's limits or obstacles differ from the ones it holds. Most substeps of
 * training end far from every obstacle and from D (measured: 80% of those of
 * case2's training are skipped). */
#define CLEAR_N 128
#define CLEAR_LEVELS 15
#define CLEAR_UNKNOWN 0xffu
#define CLEAR_EPS 1e-9
/* rad, steps of about sqrt(2) (measured: more levels or cells gain little) */
static const double clear_margin[CLEAR_LEVELS] = {-1.0,  0.005, 0.007, 0.01, 0.014,
                                                  0.02,  0.028, 0.04,  0.057, 0.08,
                                                  0.11,  0.16,  0.23,  0.32, 0.45};

typedef struct {
    /* the bytes of the limits (th_min, th_max) and obstacles it belongs to: compared as
     * bytes, a few memcmps per control step (by value they cost 1% of the step) */
    unsigned char lim[4 * sizeof(double)];
    unsigned char obs[SCN_MAX_OBSTACLES * sizeof(scn_rect_t)];
    int n_obstacles;                        /* -1 until the first use */
    double width[2], inv_width[2];          /* cell width per joint, rad, and 1 / it */
    unsigned char level[CLEAR_N * CLEAR_N]; /* each cell's level or CLEAR_UNKNOWN, th1 slowest */
} clear_map_t;

/* File scope: arm_step's callers keep no state for it (one thread, as cspace.c). */
static clear_map_t clear_map = {.n_obstacles = -1};

/* The map of s: clear_map, emptied first if it belonged to other limits or
 * obstacles; NULL for a scenario with an impossible obstacle count. */
static clear_map_t *clear_map_of(const scenario_t *s)
{
    clear_map_t *m = &clear_map;
    if (s->n_obstacles < 0 || s->n_obstacles > SCN_MAX_OBSTACLES)
        return NULL;
    const unsigned char *lo = (const unsigned char *)s->th_min;
    const unsigned char *hi = (const unsigned char *)s->th_max;
    const unsigned char *obs = (const unsigned char *)s->obs;
    const size_t half = sizeof s->th_min, obs_len = (size_t)s->n_obstacles * sizeof(scn_rect_t);
    if (m->n_obstacles == s->n_obstacles && memcmp(m->lim, lo, half) == 0 &&
        memcmp(m->lim + half, hi, half) == 0 && memcmp(m->obs, obs, obs_len) == 0)
        return m;
    memcpy(m->lim, lo, half);
    memcpy(m->lim + half, hi, half);
    memcpy(m->obs, obs, obs_len);
    m->n_obstacles = s->n_obstacles;
    for (int j = 0; j < 2; j++) {
        m->width[j] = (s->th_max[j] - s->th_min[j]) / CLEAR_N;
        m->inv_width[j] = 1.0 / m->width[j];
    }
    memset(m->level, CLEAR_UNKNOWN, sizeof m->level);
    return m;
}

/* The level of cell (i0, i1): the largest k whose grown cell is clear. */
static unsigned clear_level(const clear_map_t *m, const scenario_t *s, int i0, int i1)
{
    const double c[2] = {s->th_min[0] + (i0 + 0.5) * m->width[0],
                         s->th_min[1] + (i1 + 0.5) * m->width[1]};
    arm_trig_t t;
    double elbow[2], tip[2];
    trig_of(c, &t);
    fk_trig(&t, elbow, tip);
    unsigned k = 0;
    while (k + 1 < CLEAR_LEVELS) {
        double r[2];
        int inside = 1;
        for (int j = 0; j < 2; j++) {
            r[j] = 0.5 * m->width[j] + clear_margin[k + 1] + CLEAR_EPS;
            inside &= c[j] - r[j] > s->th_min[j] && c[j] + r[j] < s->th_max[j];
        }
        /* link 1 moves at most l1 r1, link 2 and the tip l1 r1 + l2 (r1 + r2) */
        const double b1 = ARM_L1 * r[0] + CLEAR_EPS, b2 = b1 + ARM_L2 * (r[0] + r[1]);
        if (!inside || !obstacles_clear(s, elbow, tip, b1, b2))
            break;
        k++;
    }
    return k;
}

/* The larger joint move of the substep prev -> cur, rad. */
static double max_move(const arm_state_t *prev, const arm_state_t *cur)
{
    const double d0 = fabs(cur->th[0] - prev->th[0]), d1 = fabs(cur->th[1] - prev->th[1]);
    return d0 > d1 ? d0 : d1;
}

/* 1 when the map m (may be NULL) rules out every collision of a substep that ends
 * at cur and moved each joint at most move rad. */
static int clear_by_map(clear_map_t *m, const scenario_t *s, const arm_state_t *cur,
                        double move)
{
    if (m == NULL)
        return 0;
    const double u0 = (cur->th[0] - s->th_min[0]) * m->inv_width[0];
    const double u1 = (cur->th[1] - s->th_min[1]) * m->inv_width[1];
    if (!(u0 >= 0.0 && u0 < CLEAR_N && u1 >= 0.0 && u1 < CLEAR_N))
        return 0; /* outside the box, or NaN */
    const int i0 = (int)u0, i1 = (int)u1;
    unsigned char *lv = &m->level[i0 * CLEAR_N + i1];
    if (*lv == CLEAR_UNKNOWN)
        *lv = (unsigned char)clear_level(m, s, i0, i1);
    return move <= clear_margin[*lv];
}

/* Checks the substep prev -> cur (trig tp and tc) at evenly spaced points,
 * configurations and rates interpolated linearly, in time order. 1 when an event
 * ended the step (then *st and *ev are set), else 0. */
static int check_substep(const scenario_t *s, const arm_state_t *prev, const arm_state_t *cur,
                         const arm_trig_t *tp, const arm_trig_t *tc, arm_state_t *st,
                         rl_event_t *ev)
{
    double b1, b2;
    motion_bounds(prev, cur, &b1, &b2);
    int n = geom_checks(s, b2);
    /* a clear sweep also clears cur: no check is left */
    if (n > 1 && sweep_clear(s, cur, tp, b1, b2))
        return 0;
    arm_state_t last = *prev, x;
    int joint = 0;
    for (int i = 1; i < n; i++) {
        double f = (double)i / (double)n;
        arm_trig_t t;
        double d[2];
        for (int j = 0; j < 2; j++) {
            x.th[j] = prev->th[j] + f * (cur->th[j] - prev->th[j]);
            x.thd[j] = prev->thd[j] + f * (cur->thd[j] - prev->thd[j]);
            d[j] = x.th[j] - prev->th[j];
        }
        trig_shift(tp, prev->th, d, &t);
        rl_event_kind_t k = event_at(s, &x, &t, &joint);
        if (k != RL_EV_NONE) {
            finish(st, &x, &last, k, joint, ev);
            return 1;
        }
        last = x;
    }
    rl_event_kind_t k = event_at(s, cur, tc, &joint);
    if (k != RL_EV_NONE) {
        finish(st, cur, &last, k, joint, ev);
        return 1;
    }
    return 0;
}

/* The start configuration is not checked: it is the end of a checked step, or a
 * start drawn collision-free. */
void arm_step(const scenario_t *s, arm_state_t *st, const double tau[2], int free_arm,
              rl_event_t *ev)
{
    double ts[2];
    arm_saturate(s, tau, ts);
    int n_sub = (int)(s->dt / s->substep + 0.5); /* a whole number (scn_validate) */
    arm_trig_t t0, t1;
    arm_state_t cur = *st;
    clear_map_t *m = free_arm ? NULL : clear_map_of(s);
    trig_of(cur.th, &t0);
    /* Arrival, for the substeps the map clears: every configuration their checks
     * would look at lies within `moved` rad per joint of the step's start (the sum of
     * the substeps' largest joint moves), so its tip within (l1 + 2 l2) moved of the
     * start's tip (link 2's angle phi = th1 - th2 moves at most 2 moved). */
    double moved = 0.0, elbow0[2], tip0[2];
    fk_trig(&t0, elbow0, tip0);
    for (int k = 0; k < n_sub; k++) {
        arm_state_t prev = cur;
        if (s->model == ARM_MODEL_RIGID)
            rk4_trig(ARM_MODEL_RIGID, &cur, ts, s->substep, &t0);
        else
            rk4_trig(ARM_MODEL_PAPER, &cur, ts, s->substep, &t0);
        const double move = max_move(&prev, &cur);
        moved += move;
        const int clear = free_arm || (clear_by_map(m, s, &cur, move) &&
                                       dest_clear(s, tip0, (ARM_L1 + 2.0 * ARM_L2) * moved + CLEAR_EPS));
        const int more = k + 1 < n_sub;
        /* the end's trig: the next substep's start and the checks'; the last
         * substep of a clear step needs none (the next step starts from trig_of) */
        if (!more && clear)
            break;
        trig_end(&t0, &prev, &cur, &t1);
        if (!clear && check_substep(s, &prev, &cur, &t0, &t1, st, ev))
            return;
        t0 = t1;
    }
    *st = cur;
    ev->kind = RL_EV_NONE;
    ev->joint = 0;
    ev->thd[0] = (float)cur.thd[0];
    ev->thd[1] = (float)cur.thd[1];
}
