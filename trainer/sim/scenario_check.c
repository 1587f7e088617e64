/*
 * scenario_check.c - the consistency checks of a scenario (see scenario_check.h).
 * The destination and room checks use the arm's kinematics and collision test.
 */
#include "sim/scenario_check.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "sim/arm.h"

#if RLARM_JOINTS == 2
#define SCN_REACH (ARM_L1 + ARM_L2) /* radius of the reachable disc, m */
#else
#define SCN_REACH (0.23 + 0.15 + 0.10) /* nlink_three_arm's reach, m */
#endif

/* ---- fields ------------------------------------------------------------------ */


const char *const scn_field_name[SCN_F_COUNT] = {
    [SCN_F_MODEL] = "model",          [SCN_F_DT] = "dt",
    [SCN_F_SUBSTEP] = "substep",      [SCN_F_TORQUE] = "torque_max",
    [SCN_F_MAXSTEPS] = "max_steps",   [SCN_F_TH1MIN] = "theta1_min",
    [SCN_F_TH1MAX] = "theta1_max",    [SCN_F_TH2MIN] = "theta2_min",
    [SCN_F_TH2MAX] = "theta2_max",    [SCN_F_DEST] = "dest",
    [SCN_F_TOL] = "tol",              [SCN_F_CHECK] = "check_step",
    [SCN_F_ARRIVE] = "arrive_speed",
    [SCN_F_OBS] = "obstacle",
#if RLARM_GOAL_INPUTS > 0
    [SCN_F_GOALMARGIN] = "goal_margin",
#endif
};

/* Allowed range of each number-valued field: wide enough for any sensible task,
 * narrow enough that a step never needs an absurd number of substeps or checks. */
const scn_range_t scn_field_range[SCN_F_COUNT] = {
    [SCN_F_DT] = {1e-4, 1.0},          [SCN_F_SUBSTEP] = {1e-5, 1.0},
    [SCN_F_TORQUE] = {1e-3, 1000.0},   [SCN_F_MAXSTEPS] = {1.0, 1000000.0},
    [SCN_F_TH1MIN] = {0.0, 2.0 * SCN_PI}, [SCN_F_TH1MAX] = {0.0, 2.0 * SCN_PI},
    [SCN_F_TH2MIN] = {-SCN_PI, SCN_PI}, [SCN_F_TH2MAX] = {-SCN_PI, SCN_PI},
    [SCN_F_DEST] = {-SCN_REACH, SCN_REACH}, [SCN_F_TOL] = {1e-4, 0.2},
    [SCN_F_CHECK] = {1e-3, 0.1},       [SCN_F_OBS] = {-2.0, 2.0},
    [SCN_F_ARRIVE] = {0.01, SCN_NO_SPEED_LIMIT},
#if RLARM_GOAL_INPUTS > 0
    [SCN_F_GOALMARGIN] = {0.0, 0.2},
#endif
};

#define SCN_MAX_SUBSTEPS 1000 /* dt / substep */


int scn_fail(scn_fail_t *e, scn_field_t f, unsigned involved, const char *fmt, ...)
{
    va_list ap;
    e->field = f;
    e->involved = f < SCN_F_COUNT ? involved | SCN_BIT(f) : involved;
    snprintf(e->name, sizeof e->name, "%s", f < SCN_F_COUNT ? scn_field_name[f] : "line");
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return -1;
}

int scn_in_range(scn_field_t f, double v)
{
    return v >= scn_field_range[f].lo && v <= scn_field_range[f].hi;
}

/* ---- consistency ------------------------------------------------------------- */

/* 1 when the closed rectangle meets the disc |p| <= SCN_REACH: its point nearest
 * the shoulder is within reach. */
static int rect_meets_reach(const scn_rect_t *r)
{
    double x = r->x0 > 0.0 ? r->x0 : (r->x1 < 0.0 ? r->x1 : 0.0);
    double y = r->y0 > 0.0 ? r->y0 : (r->y1 < 0.0 ? r->y1 : 0.0);
    return x * x + y * y <= SCN_REACH * SCN_REACH;
}

int scn_check_obstacle(const scn_rect_t *r, scn_fail_t *e)
{
    const double v[4] = {r->x0, r->y0, r->x1, r->y1};
    for (int k = 0; k < 4; k++)
        if (!scn_in_range(SCN_F_OBS, v[k]))
            return scn_fail(e, SCN_F_OBS, 0, "%.17g is not in the allowed range [%g, %g] m", v[k],
                        scn_field_range[SCN_F_OBS].lo, scn_field_range[SCN_F_OBS].hi);
    if (!(r->x0 < r->x1 && r->y0 < r->y1))
        return scn_fail(e, SCN_F_OBS, 0,
                        "needs X0 < X1 and Y0 < Y1 (allowed: a non-empty rectangle)");
    if (!rect_meets_reach(r))
        return scn_fail(e, SCN_F_OBS, 0,
                        "outside the reachable disc (allowed range: must meet |p| <= %g m)",
                        SCN_REACH);
    return 0;
}

/* Every number in its own range (a scenario built in code skips the reader). */
static int check_ranges(const scenario_t *s, scn_fail_t *e)
{
    const struct {
        scn_field_t f;
        double v;
    } v[] = {{SCN_F_DT, s->dt},
             {SCN_F_SUBSTEP, s->substep},
             {SCN_F_TORQUE, s->torque_max},
             {SCN_F_MAXSTEPS, s->max_steps},
             {SCN_F_TH1MIN, s->th_min[0]},
             {SCN_F_TH1MAX, s->th_max[0]},
             {SCN_F_TH2MIN, s->th_min[1]},
             {SCN_F_TH2MAX, s->th_max[1]},
             {SCN_F_DEST, s->dest[0]},
             {SCN_F_DEST, s->dest[1]},
             {SCN_F_TOL, s->tol},
             {SCN_F_CHECK, s->check_step},
             {SCN_F_ARRIVE, s->arrive_speed},
#if RLARM_GOAL_INPUTS > 0
             {SCN_F_GOALMARGIN, s->goal_margin},
#endif
    };
    if (s->model != ARM_MODEL_PAPER && s->model != ARM_MODEL_RIGID)
        return scn_fail(e, SCN_F_MODEL, 0, "unknown model (allowed: paper, rigid)");
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
        if (!scn_in_range(v[k].f, v[k].v))
            return scn_fail(e, v[k].f, 0, "%.17g is not in the allowed range [%g, %g]", v[k].v,
                        scn_field_range[v[k].f].lo, scn_field_range[v[k].f].hi);
    if (s->n_obstacles < 0 || s->n_obstacles > SCN_MAX_OBSTACLES)
        return scn_fail(e, SCN_F_OBS, 0, "%d obstacles (allowed range: 0 to %d)", s->n_obstacles,
                    SCN_MAX_OBSTACLES);
    for (int k = 0; k < s->n_obstacles; k++)
        if (scn_check_obstacle(&s->obs[k], e) != 0)
            return -1;
    return 0;
}

static int check_timing(const scenario_t *s, scn_fail_t *e)
{
    double r = s->dt / s->substep;
    if (s->substep > s->dt)
        return scn_fail(e, SCN_F_SUBSTEP, SCN_BIT(SCN_F_DT),
                    "%.17g is more than dt = %.17g (allowed range: (0, dt])", s->substep, s->dt);
    if (fabs(r - floor(r + 0.5)) > 1e-9)
        return scn_fail(e, SCN_F_SUBSTEP, SCN_BIT(SCN_F_DT),
                    "dt / substep = %.17g is not a whole number (allowed: dt a whole multiple)", r);
    if (r > SCN_MAX_SUBSTEPS + 0.5)
        return scn_fail(e, SCN_F_SUBSTEP, SCN_BIT(SCN_F_DT),
                        "dt / substep = %.17g (allowed range: 1 to %d)", r, SCN_MAX_SUBSTEPS);
    return 0;
}

static int check_limits(const scenario_t *s, scn_fail_t *e)
{
    if (!(s->th_min[0] < s->th_max[0]))
        return scn_fail(e, SCN_F_TH1MAX, SCN_BIT(SCN_F_TH1MIN),
                        "%.17g is not above theta1_min = %.17g", s->th_max[0], s->th_min[0]);
    if (!(s->th_min[1] < s->th_max[1]))
        return scn_fail(e, SCN_F_TH2MAX, SCN_BIT(SCN_F_TH2MIN),
                        "%.17g is not above theta2_min = %.17g", s->th_max[1], s->th_min[1]);
#if RLARM_JOINTS > 2
    /* the further joints and the links are built in (scn_default), not file keys */
    if (s->model != ARM_MODEL_RIGID)
        return scn_fail(e, SCN_F_MODEL, 0, "the paper model has two links (allowed: rigid)");
    if (s->links.n != RLARM_JOINTS || nlink_check(&s->links) != 0)
        return scn_fail(e, SCN_F_MODEL, 0, "the arm is not a valid %d-link arm", RLARM_JOINTS);
#endif
    return 0;
}

/* Cell centres of an n^J grid over the joint box that are free starts
 * (arm_start_ok), or with at_dest != 0 collision-free with the tip at D. */
static int grid_count(const scenario_t *s, int n, int at_dest)
{
    int cells = 1, count = 0;
    for (int j = 0; j < RLARM_JOINTS; j++)
        cells *= n;
    for (int c = 0; c < cells; c++) {
        double th[RLARM_JOINTS];
        rl_event_t ev;
        for (int j = RLARM_JOINTS - 1, r = c; j >= 0; j--, r /= n)
            th[j] = s->th_min[j] + (s->th_max[j] - s->th_min[j]) * (r % n + 0.5) / n;
        count += at_dest ? !arm_collides(s, th, &ev) && arm_at_dest(s, th) : arm_start_ok(s, th);
    }
    return count;
}

#if RLARM_JOINTS == 2
/* At least one IK solution of D inside the joint box and collision-free. */
static int check_dest(const scenario_t *s, scn_fail_t *e)
{
    const unsigned inv = SCN_BIT(SCN_F_TH1MIN) | SCN_BIT(SCN_F_TH1MAX) | SCN_BIT(SCN_F_TH2MIN) |
                         SCN_BIT(SCN_F_TH2MAX) | SCN_BIT(SCN_F_OBS);
    double sol[2][2];
    rl_event_t ev;
    if (arm_ik(s, s->dest, sol) < 0)
        return scn_fail(e, SCN_F_DEST, 0,
                        "(%.17g, %.17g) is out of reach (allowed: %g <= |D| <= %g m)", s->dest[0],
                        s->dest[1], fabs(ARM_L1 - ARM_L2), SCN_REACH);
    for (int k = 0; k < 2; k++)
        if (!arm_collides(s, sol[k], &ev))
            return 0;
    return scn_fail(e, SCN_F_DEST, inv,
                "(%.17g, %.17g): no inverse-kinematics solution is inside the joint limits and "
                "collision-free (allowed: at least one)",
                s->dest[0], s->dest[1]);
}
#else
/* More joints: some collision-free configuration of a grid over the joint box
 * has its tip within tol of D. */
#define DEST_GRID 40
static int check_dest(const scenario_t *s, scn_fail_t *e)
{
    const unsigned inv = SCN_BIT(SCN_F_TH1MIN) | SCN_BIT(SCN_F_TH1MAX) | SCN_BIT(SCN_F_TH2MIN) |
                         SCN_BIT(SCN_F_TH2MAX) | SCN_BIT(SCN_F_OBS) | SCN_BIT(SCN_F_TOL);
    if (!(hypot(s->dest[0], s->dest[1]) < SCN_REACH))
        return scn_fail(e, SCN_F_DEST, 0, "(%.17g, %.17g) is out of reach (allowed: |D| < %g m)",
                        s->dest[0], s->dest[1], SCN_REACH);
    if (grid_count(s, DEST_GRID, 1) > 0)
        return 0;
    return scn_fail(e, SCN_F_DEST, inv,
                "(%.17g, %.17g): no configuration of a %d^%d grid over the joint limits is "
                "collision-free with the tip within tol (allowed: at least one)",
                s->dest[0], s->dest[1], DEST_GRID, RLARM_JOINTS);
}
#endif

/* Room to train: enough collision-free starts away from D on a coarse grid of the
 * joint box (training draws starts by rejection and would never find one). */
#define ROOM_GRID (RLARM_JOINTS == 2 ? 50 : 14)
#define ROOM_MIN 25

static int check_room(const scenario_t *s, scn_fail_t *e)
{
    const unsigned inv = SCN_BIT(SCN_F_TH1MIN) | SCN_BIT(SCN_F_TH1MAX) | SCN_BIT(SCN_F_TH2MIN) |
                         SCN_BIT(SCN_F_TH2MAX) | SCN_BIT(SCN_F_DEST) | SCN_BIT(SCN_F_TOL);
    int cells = 1;
    for (int j = 0; j < RLARM_JOINTS; j++)
        cells *= ROOM_GRID;
    const int free_n = grid_count(s, ROOM_GRID, 0);
    if (free_n >= ROOM_MIN)
        return 0;
    return scn_fail(e, SCN_F_OBS, inv,
                "only %d of %d configurations on a grid are free starts (collision-free, away "
                "from dest; allowed: at least %d)",
                free_n, cells, ROOM_MIN);
}

#if RLARM_GOAL_INPUTS > 0
int scn_dest_clear(const scenario_t *s, const double p[2])
{
    for (int k = 0; k < s->n_obstacles; k++) {
        const scn_rect_t *r = &s->obs[k];
        const double dx = fmax(fmax(r->x0 - p[0], p[0] - r->x1), 0.0);
        const double dy = fmax(fmax(r->y0 - p[1], p[1] - r->y1), 0.0);
        if (dx * dx + dy * dy < s->goal_margin * s->goal_margin)
            return 0;
    }
    return 1;
}

/* Room for destinations: the goal trainer draws them by rejection (a free
 * configuration whose tip is clear of the obstacles by goal_margin) and would never
 * find one without enough such configurations on the room grid. */
static int check_goal(const scenario_t *s, scn_fail_t *e)
{
    int count = 0;
    for (int c = 0; c < ROOM_GRID * ROOM_GRID; c++) {
        double th[RLARM_JOINTS], p[RLARM_JOINTS + 1][2];
        rl_event_t ev;
        const int row = c / ROOM_GRID, col = c % ROOM_GRID;
        th[0] = s->th_min[0] + (s->th_max[0] - s->th_min[0]) * (row + 0.5) / ROOM_GRID;
        th[1] = s->th_min[1] + (s->th_max[1] - s->th_min[1]) * (col + 0.5) / ROOM_GRID;
        arm_points(s, th, p);
        count += !arm_collides(s, th, &ev) && scn_dest_clear(s, p[RLARM_JOINTS]);
    }
    if (count >= ROOM_MIN)
        return 0;
    return scn_fail(e, SCN_F_GOALMARGIN, SCN_BIT(SCN_F_OBS),
                    "only %d of %d configurations on a grid are collision-free with the tip "
                    "%g m clear of every obstacle (allowed: at least %d)",
                    count, ROOM_GRID * ROOM_GRID, s->goal_margin, ROOM_MIN);
}
#else
static int check_goal(const scenario_t *s, scn_fail_t *e)
{
    (void)s;
    (void)e;
    return 0;
}
#endif

int scn_check(const scenario_t *s, scn_fail_t *e)
{
    if (check_ranges(s, e) != 0 || check_timing(s, e) != 0 || check_limits(s, e) != 0 ||
        check_dest(s, e) != 0 || check_room(s, e) != 0 || check_goal(s, e) != 0)
        return -1;
    return 0;
}

int scn_validate(const scenario_t *s, char *err, size_t errlen)
{
    scn_fail_t e;
    if (scn_check(s, &e) == 0)
        return 0;
    if (err != NULL && errlen > 0)
        snprintf(err, errlen, "%s: %s", e.name, e.msg);
    return -1;
}

