/*
 * scenario.c - the default task of PAPER-NOTES, the key = value reader, the
 * whole-scenario checks and the scenario hash (see scenario.h).
 *
 * The reader fills a copy and validates every value as it is read (type and
 * range), then the whole copy (consistency); *s is written only when all passed,
 * so a bad file never leaves a half-loaded scenario behind.
 */
#include "scenario.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arm.h"
#include "tables.h"

#define SCN_PI 3.14159265358979323846
#define SCN_REACH (ARM_L1 + ARM_L2) /* radius of the reachable disc, m */
#define SCN_LINE_MAX 512

void scn_default(scenario_t *s)
{
    static const scn_rect_t obs[3] = {
        {-0.40, -0.06, -0.10, 0.00}, /* A: shelf left, just below the shoulder */
        {0.06, 0.30, 0.30, 0.48},    /* B: top right */
        {0.26, -0.02, 0.48, 0.10},   /* C: right, below B */
    };
    memset(s, 0, sizeof *s);
    s->model = ARM_MODEL_PAPER;
    s->dt = 0.02;
    s->substep = 0.01;
    s->torque_max = 20.0;
    s->th_min[0] = SCN_PI / 4.0;
    s->th_max[0] = 7.0 * SCN_PI / 4.0;
    s->th_min[1] = -3.0 * SCN_PI / 4.0;
    s->th_max[1] = 3.0 * SCN_PI / 4.0;
    s->dest[0] = -0.193;
    s->dest[1] = 0.395;
    s->tol = 0.03;
    s->check_step = 0.01;
    s->arrive_speed = SCN_NO_SPEED_LIMIT;
    s->max_steps = 100;
    s->n_obstacles = 3;
    memcpy(s->obs, obs, sizeof obs);
}

/* ---- fields ------------------------------------------------------------------ */

/* The keys of a file; F_OBS may repeat. Also the fields consistency errors name. */
typedef enum {
    F_MODEL, F_DT, F_SUBSTEP, F_TORQUE, F_MAXSTEPS, F_TH1MIN, F_TH1MAX, F_TH2MIN, F_TH2MAX,
    F_DEST, F_TOL, F_CHECK, F_ARRIVE, F_OBS, F_COUNT
} scn_field_t;

static const char *const field_name[F_COUNT] = {
    [F_MODEL] = "model",          [F_DT] = "dt",
    [F_SUBSTEP] = "substep",      [F_TORQUE] = "torque_max",
    [F_MAXSTEPS] = "max_steps",   [F_TH1MIN] = "theta1_min",
    [F_TH1MAX] = "theta1_max",    [F_TH2MIN] = "theta2_min",
    [F_TH2MAX] = "theta2_max",    [F_DEST] = "dest",
    [F_TOL] = "tol",              [F_CHECK] = "check_step",
    [F_ARRIVE] = "arrive_speed",
    [F_OBS] = "obstacle",
};

/* Allowed range of each number-valued field: wide enough for any sensible task,
 * narrow enough that a step never needs an absurd number of substeps or checks. */
typedef struct {
    double lo, hi;
} scn_range_t;

static const scn_range_t field_range[F_COUNT] = {
    [F_DT] = {1e-4, 1.0},          [F_SUBSTEP] = {1e-5, 1.0},
    [F_TORQUE] = {1e-3, 1000.0},   [F_MAXSTEPS] = {1.0, 1000000.0},
    [F_TH1MIN] = {0.0, 2.0 * SCN_PI}, [F_TH1MAX] = {0.0, 2.0 * SCN_PI},
    [F_TH2MIN] = {-SCN_PI, SCN_PI}, [F_TH2MAX] = {-SCN_PI, SCN_PI},
    [F_DEST] = {-SCN_REACH, SCN_REACH}, [F_TOL] = {1e-4, 0.2},
    [F_CHECK] = {1e-3, 0.1},       [F_OBS] = {-2.0, 2.0},
    [F_ARRIVE] = {0.01, SCN_NO_SPEED_LIMIT},
};

#define SCN_MAX_SUBSTEPS 1000 /* dt / substep */

/* A consistency failure: the field to name and the other fields involved. */
typedef struct {
    scn_field_t field; /* F_COUNT: not a known field (name says what) */
    unsigned involved; /* bit mask of scn_field_t */
    char name[40];     /* what the message names: the field, or an unknown key */
    char msg[200];
} scn_fail_t;

#define BIT(f) (1u << (f))

static int fail(scn_fail_t *e, scn_field_t f, unsigned involved, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int fail(scn_fail_t *e, scn_field_t f, unsigned involved, const char *fmt, ...)
{
    va_list ap;
    e->field = f;
    e->involved = f < F_COUNT ? involved | BIT(f) : involved;
    snprintf(e->name, sizeof e->name, "%s", f < F_COUNT ? field_name[f] : "line");
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return -1;
}

static int in_range(scn_field_t f, double v)
{
    return v >= field_range[f].lo && v <= field_range[f].hi;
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

static int check_obstacle(const scn_rect_t *r, scn_fail_t *e)
{
    const double v[4] = {r->x0, r->y0, r->x1, r->y1};
    for (int k = 0; k < 4; k++)
        if (!in_range(F_OBS, v[k]))
            return fail(e, F_OBS, 0, "%.17g is not in the allowed range [%g, %g] m", v[k],
                        field_range[F_OBS].lo, field_range[F_OBS].hi);
    if (!(r->x0 < r->x1 && r->y0 < r->y1))
        return fail(e, F_OBS, 0, "needs X0 < X1 and Y0 < Y1 (allowed: a non-empty rectangle)");
    if (!rect_meets_reach(r))
        return fail(e, F_OBS, 0,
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
    } v[] = {{F_DT, s->dt},           {F_SUBSTEP, s->substep}, {F_TORQUE, s->torque_max},
             {F_MAXSTEPS, s->max_steps}, {F_TH1MIN, s->th_min[0]}, {F_TH1MAX, s->th_max[0]},
             {F_TH2MIN, s->th_min[1]}, {F_TH2MAX, s->th_max[1]}, {F_DEST, s->dest[0]},
             {F_DEST, s->dest[1]},     {F_TOL, s->tol},         {F_CHECK, s->check_step},
             {F_ARRIVE, s->arrive_speed}};
    if (s->model != ARM_MODEL_PAPER && s->model != ARM_MODEL_RIGID)
        return fail(e, F_MODEL, 0, "unknown model (allowed: paper, rigid)");
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
        if (!in_range(v[k].f, v[k].v))
            return fail(e, v[k].f, 0, "%.17g is not in the allowed range [%g, %g]", v[k].v,
                        field_range[v[k].f].lo, field_range[v[k].f].hi);
    if (s->n_obstacles < 0 || s->n_obstacles > SCN_MAX_OBSTACLES)
        return fail(e, F_OBS, 0, "%d obstacles (allowed range: 0 to %d)", s->n_obstacles,
                    SCN_MAX_OBSTACLES);
    for (int k = 0; k < s->n_obstacles; k++)
        if (check_obstacle(&s->obs[k], e) != 0)
            return -1;
    return 0;
}

static int check_timing(const scenario_t *s, scn_fail_t *e)
{
    double r = s->dt / s->substep;
    if (s->substep > s->dt)
        return fail(e, F_SUBSTEP, BIT(F_DT),
                    "%.17g is more than dt = %.17g (allowed range: (0, dt])", s->substep, s->dt);
    if (fabs(r - floor(r + 0.5)) > 1e-9)
        return fail(e, F_SUBSTEP, BIT(F_DT),
                    "dt / substep = %.17g is not a whole number (allowed: dt a whole multiple)", r);
    if (r > SCN_MAX_SUBSTEPS + 0.5)
        return fail(e, F_SUBSTEP, BIT(F_DT), "dt / substep = %.17g (allowed range: 1 to %d)", r,
                    SCN_MAX_SUBSTEPS);
    return 0;
}

static int check_limits(const scenario_t *s, scn_fail_t *e)
{
    if (!(s->th_min[0] < s->th_max[0]))
        return fail(e, F_TH1MAX, BIT(F_TH1MIN), "%.17g is not above theta1_min = %.17g",
                    s->th_max[0], s->th_min[0]);
    if (!(s->th_min[1] < s->th_max[1]))
        return fail(e, F_TH2MAX, BIT(F_TH2MIN), "%.17g is not above theta2_min = %.17g",
                    s->th_max[1], s->th_min[1]);
    return 0;
}

/* At least one IK solution of D inside the joint box and collision-free. */
static int check_dest(const scenario_t *s, scn_fail_t *e)
{
    const unsigned inv = BIT(F_TH1MIN) | BIT(F_TH1MAX) | BIT(F_TH2MIN) | BIT(F_TH2MAX) |
                         BIT(F_OBS);
    double sol[2][2];
    rl_event_t ev;
    if (arm_ik(s, s->dest, sol) < 0)
        return fail(e, F_DEST, 0, "(%.17g, %.17g) is out of reach (allowed: %g <= |D| <= %g m)",
                    s->dest[0], s->dest[1], fabs(ARM_L1 - ARM_L2), SCN_REACH);
    for (int k = 0; k < 2; k++)
        if (!arm_collides(s, sol[k], &ev))
            return 0;
    return fail(e, F_DEST, inv,
                "(%.17g, %.17g): no inverse-kinematics solution is inside the joint limits and "
                "collision-free (allowed: at least one)",
                s->dest[0], s->dest[1]);
}

/* Room to train: enough collision-free starts away from D on a coarse grid of the
 * joint box (training draws starts by rejection and would never find one). */
#define ROOM_GRID 50
#define ROOM_MIN 25

static int check_room(const scenario_t *s, scn_fail_t *e)
{
    const unsigned inv = BIT(F_TH1MIN) | BIT(F_TH1MAX) | BIT(F_TH2MIN) | BIT(F_TH2MAX) |
                         BIT(F_DEST) | BIT(F_TOL);
    int free_n = 0;
    for (int i = 0; i < ROOM_GRID; i++)
        for (int j = 0; j < ROOM_GRID; j++) {
            const double th[2] = {
                s->th_min[0] + (s->th_max[0] - s->th_min[0]) * (i + 0.5) / ROOM_GRID,
                s->th_min[1] + (s->th_max[1] - s->th_min[1]) * (j + 0.5) / ROOM_GRID};
            free_n += arm_start_ok(s, th);
        }
    if (free_n >= ROOM_MIN)
        return 0;
    return fail(e, F_OBS, inv,
                "only %d of %d configurations on a grid are free starts (collision-free, away "
                "from dest; allowed: at least %d)",
                free_n, ROOM_GRID * ROOM_GRID, ROOM_MIN);
}

static int validate(const scenario_t *s, scn_fail_t *e)
{
    if (check_ranges(s, e) != 0 || check_timing(s, e) != 0 || check_limits(s, e) != 0 ||
        check_dest(s, e) != 0 || check_room(s, e) != 0)
        return -1;
    return 0;
}

int scn_validate(const scenario_t *s, char *err, size_t errlen)
{
    scn_fail_t e;
    if (validate(s, &e) == 0)
        return 0;
    if (err != NULL && errlen > 0)
        snprintf(err, errlen, "%s: %s", e.name, e.msg);
    return -1;
}

/* ---- the reader ---------------------------------------------------------------- */

/* Reader state: the copy being filled and where each field was last set. */
typedef struct {
    scenario_t s;
    int line_of[F_COUNT]; /* 0: not set by the file */
    int line;             /* current line */
} scn_reader_t;

static char *trim(char *p)
{
    while (*p == ' ' || *p == '\t')
        p++;
    char *end = p + strlen(p);
    while (end > p && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r' || end[-1] == '\n'))
        *--end = '\0';
    return p;
}

/* Exactly n comma-separated finite numbers in field f's range. */
static int parse_numbers(char *text, int n, scn_field_t f, double *out, scn_fail_t *e)
{
    char *p = text;
    for (int k = 0; k < n; k++) {
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        while (*end == ' ' || *end == '\t')
            end++;
        if (end == p || errno != 0 || !isfinite(v) || *end != (k + 1 < n ? ',' : '\0'))
            return fail(e, f, 0, "'%s' is not %d comma-separated number%s in [%g, %g]", text,
                        n, n > 1 ? "s" : "", field_range[f].lo, field_range[f].hi);
        if (!in_range(f, v))
            return fail(e, f, 0, "%.17g is not in the allowed range [%g, %g]", v,
                        field_range[f].lo, field_range[f].hi);
        out[k] = v;
        p = end + 1;
    }
    return 0;
}

static int set_model(scn_reader_t *r, const char *v, scn_fail_t *e)
{
    if (strcmp(v, "paper") == 0)
        r->s.model = ARM_MODEL_PAPER;
    else if (strcmp(v, "rigid") == 0)
        r->s.model = ARM_MODEL_RIGID;
    else
        return fail(e, F_MODEL, 0, "'%s' is not a model (allowed: paper, rigid)", v);
    return 0;
}

static int set_max_steps(scn_reader_t *r, const char *v, scn_fail_t *e)
{
    char *end;
    errno = 0;
    long n = strtol(v, &end, 10);
    if (end == v || *end != '\0' || errno != 0 || n < 1 || n > 1000000)
        return fail(e, F_MAXSTEPS, 0, "'%s' is not an integer in the allowed range [1, 1000000]",
                    v);
    r->s.max_steps = (int)n;
    return 0;
}

static int add_obstacle(scn_reader_t *r, char *v, scn_fail_t *e)
{
    double x[4];
    if (parse_numbers(v, 4, F_OBS, x, e) != 0)
        return -1;
    if (r->line_of[F_OBS] == 0)
        r->s.n_obstacles = 0; /* the file's first obstacle replaces the defaults */
    if (r->s.n_obstacles >= SCN_MAX_OBSTACLES)
        return fail(e, F_OBS, 0, "more than %d obstacles (allowed range: 0 to %d)",
                    SCN_MAX_OBSTACLES, SCN_MAX_OBSTACLES);
    scn_rect_t rect = {x[0], x[1], x[2], x[3]};
    if (check_obstacle(&rect, e) != 0)
        return -1;
    r->s.obs[r->s.n_obstacles++] = rect;
    return 0;
}

/* Where a number-valued key stores its values. */
static double *field_ptr(scenario_t *s, scn_field_t f)
{
    switch (f) {
    case F_DT: return &s->dt;
    case F_SUBSTEP: return &s->substep;
    case F_TORQUE: return &s->torque_max;
    case F_TH1MIN: return &s->th_min[0];
    case F_TH1MAX: return &s->th_max[0];
    case F_TH2MIN: return &s->th_min[1];
    case F_TH2MAX: return &s->th_max[1];
    case F_DEST: return s->dest;
    case F_TOL: return &s->tol;
    case F_CHECK: return &s->check_step;
    case F_ARRIVE: return &s->arrive_speed;
    default: return NULL;
    }
}

static int set_field(scn_reader_t *r, const char *key, char *val, scn_fail_t *e)
{
    int f = 0;
    while (f < F_COUNT && strcmp(key, field_name[f]) != 0)
        f++;
    if (f == F_COUNT) {
        fail(e, F_COUNT, 0, "unknown key (allowed: model, dt, substep, torque_max, max_steps, "
                            "theta1_min, theta1_max, theta2_min, theta2_max, dest, tol, "
                            "check_step, arrive_speed, obstacle)");
        snprintf(e->name, sizeof e->name, "%.39s", key);
        return -1;
    }
    if (f != F_OBS && r->line_of[f] != 0)
        return fail(e, (scn_field_t)f, 0, "set twice (first on line %d; allowed: once)",
                    r->line_of[f]);
    int rc;
    if (f == F_MODEL)
        rc = set_model(r, val, e);
    else if (f == F_MAXSTEPS)
        rc = set_max_steps(r, val, e);
    else if (f == F_OBS)
        rc = add_obstacle(r, val, e);
    else
        rc = parse_numbers(val, f == F_DEST ? 2 : 1, (scn_field_t)f,
                           field_ptr(&r->s, (scn_field_t)f), e);
    if (rc == 0)
        r->line_of[f] = r->line;
    return rc;
}

/* One line: blank, a comment, or KEY = VALUE. */
static int read_line(scn_reader_t *r, char *buf, scn_fail_t *e)
{
    char *hash = strchr(buf, '#');
    if (hash != NULL)
        *hash = '\0';
    char *p = trim(buf);
    if (*p == '\0')
        return 0;
    char *eq = strchr(p, '=');
    if (eq == NULL) {
        fail(e, F_COUNT, 0, "'%.60s' is not KEY = VALUE (allowed keys: see scenario.h)", p);
        return -1;
    }
    *eq = '\0';
    char *key = trim(p);
    char *val = trim(eq + 1);
    return set_field(r, key, val, e);
}

/* The line to blame for a consistency failure: the named field's, else the
 * latest line of the fields involved, else the end of the file. */
static int blame_line(const scn_reader_t *r, const scn_fail_t *e)
{
    if (e->field < F_COUNT && r->line_of[e->field] != 0)
        return r->line_of[e->field];
    int line = 0;
    for (int f = 0; f < F_COUNT; f++)
        if ((e->involved & BIT(f)) && r->line_of[f] > line)
            line = r->line_of[f];
    return line != 0 ? line : r->line;
}

/* getline, not fgets: it reports the true length, so that a NUL byte or an overlong
 * line is refused instead of silently cutting the line short. */
static int read_file(scn_reader_t *r, FILE *fp, scn_fail_t *e)
{
    char *buf = NULL;
    size_t cap = 0;
    ssize_t n;
    int rc = 0;
    while (rc == 0 && (n = getline(&buf, &cap, fp)) >= 0) {
        r->line++;
        if ((size_t)n > SCN_LINE_MAX - 2)
            rc = fail(e, F_COUNT, 0, "longer than %d characters (allowed: shorter)",
                      SCN_LINE_MAX - 2);
        else if (memchr(buf, '\0', (size_t)n) != NULL)
            rc = fail(e, F_COUNT, 0, "holds a NUL byte (allowed: text)");
        else
            rc = read_line(r, buf, e);
    }
    if (rc == 0 && ferror(fp))
        rc = fail(e, F_COUNT, 0, "read error: %s", strerror(errno));
    free(buf);
    return rc;
}

int scn_load(scenario_t *s, const char *path, char *err, size_t errlen)
{
    scn_reader_t r;
    scn_fail_t e;
    memset(&r, 0, sizeof r);
    r.s = *s;
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        if (err != NULL && errlen > 0)
            snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    int rc = read_file(&r, fp, &e);
    fclose(fp);
    int line = r.line;
    if (rc == 0 && validate(&r.s, &e) != 0) {
        rc = -1;
        line = blame_line(&r, &e);
    }
    if (rc != 0) {
        if (err != NULL && errlen > 0)
            snprintf(err, errlen, "%s:%d: %s: %s", path, line, e.name, e.msg);
        return -1;
    }
    *s = r.s;
    return 0;
}

/* ---- hash ---------------------------------------------------------------------- */

/* Appends "name=%.17g\n" lines: the canonical text the hash is taken over. */
static size_t put(char *buf, size_t len, size_t cap, const char *name, double v)
{
    int n = snprintf(buf + len, cap - len, "%s=%.17g\n", name, v);
    return n > 0 && (size_t)n < cap - len ? len + (size_t)n : cap;
}

unsigned long scn_hash(const scenario_t *s)
{
    char buf[2048];
    size_t n = 0, cap = sizeof buf;
    n = put(buf, n, cap, "model", (double)s->model);
    n = put(buf, n, cap, "dt", s->dt);
    n = put(buf, n, cap, "substep", s->substep);
    n = put(buf, n, cap, "torque_max", s->torque_max);
    n = put(buf, n, cap, "theta1_min", s->th_min[0]);
    n = put(buf, n, cap, "theta1_max", s->th_max[0]);
    n = put(buf, n, cap, "theta2_min", s->th_min[1]);
    n = put(buf, n, cap, "theta2_max", s->th_max[1]);
    n = put(buf, n, cap, "dest_x", s->dest[0]);
    n = put(buf, n, cap, "dest_y", s->dest[1]);
    n = put(buf, n, cap, "tol", s->tol);
    n = put(buf, n, cap, "check_step", s->check_step);
    n = put(buf, n, cap, "arrive_speed", s->arrive_speed);
    n = put(buf, n, cap, "max_steps", (double)s->max_steps);
    n = put(buf, n, cap, "n_obstacles", (double)s->n_obstacles);
    for (int k = 0; k < s->n_obstacles && k < SCN_MAX_OBSTACLES; k++) {
        n = put(buf, n, cap, "x0", s->obs[k].x0);
        n = put(buf, n, cap, "y0", s->obs[k].y0);
        n = put(buf, n, cap, "x1", s->obs[k].x1);
        n = put(buf, n, cap, "y1", s->obs[k].y1);
    }
    if (n > cap - 1)
        n = cap - 1; /* cannot happen: 2 KB holds 46 lines of at most 36 characters */
    return (unsigned long)tbl_crc32(0, buf, n); /* CRC-32 of tables.h */
}
