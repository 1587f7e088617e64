/*
 * scenario_file.c - the key = value reader and the scenario hash (see
 * scenario_file.h). Keys, ranges and the whole-scenario checks are the model's
 * (sim/scenario_check.h).
 */
#include "io/scenario_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/fio.h"
#include "io/numlist.h"
#include "rlarm_ctrl.h"
#include "sim/scenario_check.h"

#define SCN_LINE_MAX 512
#if RLARM_GOAL_INPUTS > 0
#define SCN_GOAL_KEYS ", goal_margin"
#else
#define SCN_GOAL_KEYS ""
#endif



/* Reader state: the copy being filled and where each field was last set. */
typedef struct {
    scenario_t s;
    int line_of[SCN_F_COUNT]; /* 0: not set by the file */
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
    const scn_range_t *r = &scn_field_range[f];
    if (numlist_parse(text, n, 1, out) != 0)
        return scn_fail(e, f, 0, "'%s' is not %d comma-separated number%s in [%g, %g]", text, n,
                        n > 1 ? "s" : "", r->lo, r->hi);
    for (int k = 0; k < n; k++)
        if (!scn_in_range(f, out[k]))
            return scn_fail(e, f, 0, "%.17g is not in the allowed range [%g, %g]", out[k], r->lo,
                            r->hi);
    return 0;
}

static int set_model(scn_reader_t *r, const char *v, scn_fail_t *e)
{
    for (int m = 0; m < ARM_MODEL_COUNT; m++)
        if (strcmp(v, arm_model_name[m]) == 0) {
            r->s.model = (arm_model_t)m;
            return 0;
        }
    return scn_fail(e, SCN_F_MODEL, 0, "'%s' is not a model (allowed: paper, rigid)", v);
}

static int set_max_steps(scn_reader_t *r, const char *v, scn_fail_t *e)
{
    char *end;
    errno = 0;
    long n = strtol(v, &end, 10);
    if (end == v || *end != '\0' || errno != 0 || n < 1 || n > 1000000)
        return scn_fail(e, SCN_F_MAXSTEPS, 0,
                        "'%s' is not an integer in the allowed range [1, 1000000]", v);
    r->s.max_steps = (int)n;
    return 0;
}

static int add_obstacle(scn_reader_t *r, char *v, scn_fail_t *e)
{
    double x[4];
    if (parse_numbers(v, 4, SCN_F_OBS, x, e) != 0)
        return -1;
    if (r->line_of[SCN_F_OBS] == 0)
        r->s.n_obstacles = 0; /* the file's first obstacle replaces the defaults */
    if (r->s.n_obstacles >= SCN_MAX_OBSTACLES)
        return scn_fail(e, SCN_F_OBS, 0, "more than %d obstacles (allowed range: 0 to %d)",
                    SCN_MAX_OBSTACLES, SCN_MAX_OBSTACLES);
    scn_rect_t rect = {x[0], x[1], x[2], x[3]};
    if (scn_check_obstacle(&rect, e) != 0)
        return -1;
    r->s.obs[r->s.n_obstacles++] = rect;
    return 0;
}

/* Where a number-valued key stores its values. */
static double *field_ptr(scenario_t *s, scn_field_t f)
{
    switch (f) {
    case SCN_F_DT: return &s->dt;
    case SCN_F_SUBSTEP: return &s->substep;
    case SCN_F_TORQUE: return &s->torque_max;
    case SCN_F_TH1MIN: return &s->th_min[0];
    case SCN_F_TH1MAX: return &s->th_max[0];
    case SCN_F_TH2MIN: return &s->th_min[1];
    case SCN_F_TH2MAX: return &s->th_max[1];
    case SCN_F_DEST: return s->dest;
    case SCN_F_TOL: return &s->tol;
    case SCN_F_CHECK: return &s->check_step;
    case SCN_F_ARRIVE: return &s->arrive_speed;
#if RLARM_GOAL_INPUTS > 0
    case SCN_F_GOALMARGIN: return &s->goal_margin;
#endif
    default: return NULL;
    }
}

static int set_field(scn_reader_t *r, const char *key, char *val, scn_fail_t *e)
{
    int f = 0;
    while (f < SCN_F_COUNT && strcmp(key, scn_field_name[f]) != 0)
        f++;
    if (f == SCN_F_COUNT) {
        scn_fail(e, SCN_F_COUNT, 0,
                 "unknown key (allowed: model, dt, substep, torque_max, max_steps, "
                 "theta1_min, theta1_max, theta2_min, theta2_max, dest, tol, "
                 "check_step, arrive_speed, obstacle" SCN_GOAL_KEYS ")");
        snprintf(e->name, sizeof e->name, "%.39s", key);
        return -1;
    }
    if (f != SCN_F_OBS && r->line_of[f] != 0)
        return scn_fail(e, (scn_field_t)f, 0, "set twice (first on line %d; allowed: once)",
                    r->line_of[f]);
    int rc;
    if (f == SCN_F_MODEL)
        rc = set_model(r, val, e);
    else if (f == SCN_F_MAXSTEPS)
        rc = set_max_steps(r, val, e);
    else if (f == SCN_F_OBS)
        rc = add_obstacle(r, val, e);
    else
        rc = parse_numbers(val, f == SCN_F_DEST ? 2 : 1, (scn_field_t)f,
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
        scn_fail(e, SCN_F_COUNT, 0,
                 "'%.60s' is not KEY = VALUE (allowed: KEY = VALUE, or a # comment)", p);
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
    if (e->field < SCN_F_COUNT && r->line_of[e->field] != 0)
        return r->line_of[e->field];
    int line = 0;
    for (int f = 0; f < SCN_F_COUNT; f++)
        if ((e->involved & SCN_BIT(f)) && r->line_of[f] > line)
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
    char whybuf[160];
    const char *why;
    while (rc == 0 && (n = getline(&buf, &cap, fp)) >= 0) {
        size_t len = (size_t)n;
        r->line++;
        if ((size_t)n > SCN_LINE_MAX - 2)
            rc = scn_fail(e, SCN_F_COUNT, 0, "longer than %d characters (allowed: shorter)",
                      SCN_LINE_MAX - 2);
        else if ((why = fio_text_line(buf, &len, r->line == 1, whybuf, sizeof whybuf)) != NULL)
            rc = scn_fail(e, SCN_F_COUNT, 0, "%s", why);
        else
            rc = read_line(r, buf, e);
    }
    if (rc == 0 && ferror(fp))
        rc = scn_fail(e, SCN_F_COUNT, 0, "read error: %s", strerror(errno));
    free(buf);
    return rc;
}

int scn_load(scenario_t *s, const char *path, char *err, size_t errlen)
{
    scn_reader_t r;
    scn_fail_t e;
    memset(&r, 0, sizeof r);
    r.s = *s;
    char msg[1300];
    FILE *fp = fio_open_read(path, "r", msg, sizeof msg);
    if (fp == NULL) {
        if (err != NULL && errlen > 0)
            snprintf(err, errlen, "%s", msg);
        return -1;
    }
    int rc = read_file(&r, fp, &e);
    fclose(fp);
    int line = r.line;
    if (rc == 0 && scn_check(&r.s, &e) != 0) {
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
    char buf[RLARM_JOINTS == 2 ? 2048 : 4096];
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
#if RLARM_JOINTS > 2
    /* the further joints and the arm: only in builds with more joints, so that the
     * 2-joint build's hashes stay what they were */
    for (int j = 2; j < RLARM_JOINTS; j++) {
        n = put(buf, n, cap, "theta_min", s->th_min[j]);
        n = put(buf, n, cap, "theta_max", s->th_max[j]);
    }
    const nlink_arm_t *a = &s->links;
    for (int k = 0; k < a->n && k < NLINK_MAX; k++) {
        n = put(buf, n, cap, "l", a->l[k]);
        n = put(buf, n, cap, "m", a->m[k]);
        n = put(buf, n, cap, "com", a->com[k]);
        n = put(buf, n, cap, "inertia", a->inertia[k]);
        n = put(buf, n, cap, "tau_max", a->tau_max[k]);
    }
    for (int k = 0; k < a->n_points && k < NLINK_MAX_POINTS; k++) {
        n = put(buf, n, cap, "point_link", (double)a->pt[k].link);
        n = put(buf, n, cap, "point_s", a->pt[k].s);
        n = put(buf, n, cap, "point_m", a->pt[k].m);
    }
    n = put(buf, n, cap, "g", a->g);
#endif
#if RLARM_GOAL_INPUTS > 0
    n = put(buf, n, cap, "goal_margin", s->goal_margin); /* goal builds only, as above */
#endif
    if (n > cap - 1)
        n = cap - 1; /* cannot happen: 2 KB holds 46 lines of at most 36 characters
                        (three joints: 4 KB, 103 lines) */
    return (unsigned long)ctrl_crc32(0, buf, n); /* the one CRC-32, ctrl_crc32 */
}

int scn_open(scenario_t *s, const char *path, char *err, size_t errlen)
{
    scn_default(s);
    return path ? scn_load(s, path, err, errlen) : 0;
}
