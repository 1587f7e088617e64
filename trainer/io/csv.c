/* csv.c - the CSV files of a run (see csv.h). */
#include "io/csv.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/numlist.h"
#include "io/path.h"

int csv_log_row(FILE *log, uint32_t cycle, const train_stats_t *s, double wall)
{
    const double trials = s->trials ? (double)s->trials : 1.0;
    fprintf(log, "%u,%u,%u,%u,%llu,%.6f,%u,%u,%u,%.6f,%.3f\n", cycle, s->successes,
            s->obstacle_hits + s->limit_hits, s->timeouts, (unsigned long long)s->steps,
            s->return_sum / trials, s->obstacle_hits, s->limit_hits, s->speed_penalties,
            s->successes ? s->arrival_speed_sum / s->successes : 0.0, wall);
    return fflush(log) == 0 ? 0 : -1;
}

int csv_log_truncate(const char *path, uint32_t cycles, char *err, size_t errlen)
{
    FILE *in = fopen(path, "r");
    if (!in) {
        snprintf(err, errlen, "%s: cannot open to resume: %s", path, strerror(errno));
        return -1;
    }
    char tmp[IO_PATH_MAX], line[1024];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = fopen(tmp, "w");
    if (!out) {
        snprintf(err, errlen, "%s: cannot write: %s", tmp, strerror(errno));
        fclose(in);
        return -1;
    }
    uint32_t rows = 0;
    int ok = fgets(line, sizeof line, in) && !strcmp(line, CSV_LOG_HEADER);
    if (ok)
        fputs(line, out);
    while (ok && rows < cycles && fgets(line, sizeof line, in)) {
        fputs(line, out);
        rows++;
    }
    fclose(in);
    ok = ok && rows == cycles;
    if (fclose(out) != 0 || !ok || rename(tmp, path) != 0) {
        unlink(tmp);
        snprintf(err, errlen, "%s: has %u rows, the checkpoint needs %u", path, rows, cycles);
        return -1;
    }
    return 0;
}

int csv_eval_write(const char *dir, const eval_start_t *st, const eval_result_t *res, int n,
                   char *err, size_t errlen)
{
    char path[IO_PATH_MAX];
    snprintf(path, sizeof path, "%s/eval.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        return -1;
    }
    fputs(CSV_EVAL_HEADER, f);
    for (int i = 0; i < n; i++) {
        fprintf(f, "%s,", st[i].name);
        for (int j = 0; j < RLARM_JOINTS; j++)
            fprintf(f, "%.6f,", st[i].th[j]);
        fprintf(f, "%s,%s,%d,", st[i].label == CS_REACHABLE ? "reachable" : "trapped",
                eval_outcome_name(res[i].outcome), res[i].steps);
        if (res[i].outcome == RL_EV_SUCCESS)
            fprintf(f, "%.4f", res[i].arrival_speed);
        fprintf(f, ",%.4f\n", res[i].torque_change);
    }
    if (fclose(f) != 0) {
        snprintf(err, errlen, "%s: write failed", path);
        return -1;
    }
    return 0;
}

#if RLARM_JOINTS == 2
const char csv_trace_header[] =
    "step,t,theta1,theta1dot,theta2,theta2dot,tau1,tau2,V,elbow_x,elbow_y,tip_x,tip_y,event\n";
#else
const char csv_trace_header[] =
    "step,t,theta1,theta1dot,theta2,theta2dot,theta3,theta3dot,tau1,tau2,tau3,V,elbow_x,"
    "elbow_y,wrist_x,wrist_y,tip_x,tip_y,event\n";
#endif

void csv_trace_row(void *ctx, int step, double t, const arm_state_t *s,
                   const double tau[RLARM_JOINTS], double v, const char *event)
{
    const csv_trace_t *c = ctx;
    FILE *file = c->file;
    double p[RLARM_JOINTS + 1][2];
    arm_points(c->scn, s->th, p);
    fprintf(file, "%d,%.6f", step, t);
    for (int j = 0; j < RLARM_JOINTS; j++)
        fprintf(file, ",%.9g,%.9g", s->th[j], s->thd[j]);
    for (int j = 0; j < RLARM_JOINTS; j++)
        fprintf(file, ",%.9g", tau[j]);
    fprintf(file, ",%.9g", v);
    for (int j = 1; j <= RLARM_JOINTS; j++)
        fprintf(file, ",%.6f,%.6f", p[j][0], p[j][1]);
    fprintf(file, ",%s\n", event);
}

/* ---- reading back --------------------------------------------------------- */

/* A reader of one CSV file: the line being read and where it is. */
typedef struct {
    FILE *f;
    const char *path;
    char line[1024];
    char *p;  /* next field */
    int row;  /* line number, 1 = the header */
    char *err;
    size_t errlen;
} rd_t;

static int rd_fail(rd_t *r, const char *col, const char *what)
{
    snprintf(r->err, r->errlen, "%s:%d: %s: %s", r->path, r->row, col, what);
    return -1;
}

/* Open path and check its header line. 0, or -1 with a message. */
static int rd_open(rd_t *r, const char *path, const char *header, char *err, size_t errlen)
{
    r->path = path;
    r->row = 1;
    r->err = err;
    r->errlen = errlen;
    if (!(r->f = fopen(path, "r"))) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (!fgets(r->line, sizeof r->line, r->f) || strcmp(r->line, header) != 0) {
        fclose(r->f);
        snprintf(err, errlen, "%s:1: header is not %.*s", path, (int)strlen(header) - 1, header);
        return -1;
    }
    return 0;
}

/* The next row into r->line: 1, 0 at the end, -1 for a line too long. */
static int rd_row(rd_t *r)
{
    if (!fgets(r->line, sizeof r->line, r->f))
        return 0;
    r->row++;
    r->p = r->line;
    if (!strchr(r->line, '\n') && !feof(r->f))
        return rd_fail(r, "line", "longer than 1023 characters");
    r->line[strcspn(r->line, "\r\n")] = '\0';
    return 1;
}

/* The next field of the row, as text (NUL-terminated in place), or NULL at its end. */
static char *rd_text(rd_t *r)
{
    if (!r->p)
        return NULL;
    char *s = r->p, *c = strchr(s, ',');
    if (c)
        *c = '\0';
    r->p = c ? c + 1 : NULL;
    return s;
}

/* The next field as a whole number in [0, max]. 0, or -1 with a message. */
static int rd_uint(rd_t *r, const char *col, unsigned long long max, unsigned long long *v)
{
    const char *s = rd_text(r);
    char *end;
    errno = 0;
    if (!s || !*s || *s == '-' || (*v = strtoull(s, &end, 10), *end) || errno || *v > max)
        return rd_fail(r, col, "not a whole number in range");
    return 0;
}

/* The next field as a finite number; empty gives 0 when empty_ok. 0, or -1. */
static int rd_double(rd_t *r, const char *col, int empty_ok, double *v)
{
    const char *s = rd_text(r);
    *v = 0.0;
    if (s && !*s && empty_ok)
        return 0;
    if (!s || numlist_parse(s, 1, 0, v) != 0)
        return rd_fail(r, col, "not a finite number");
    return 0;
}

/* The end of a row: no field left. */
static int rd_end(rd_t *r)
{
    return r->p ? rd_fail(r, "row", "more fields than the header") : 0;
}

static int rd_close(rd_t *r, int rc)
{
    fclose(r->f);
    return rc;
}

int csv_log_read(const char *path, summary_cycle_t *c, int max, int *n, char *err,
                 size_t errlen)
{
    rd_t r;
    if (rd_open(&r, path, CSV_LOG_HEADER, err, errlen) != 0)
        return -1;
    int k = 0, got;
    while ((got = rd_row(&r)) == 1) {
        unsigned long long cycle, v[4];
        if (k == max)
            return rd_close(&r, rd_fail(&r, "cycle", "more rows than this build reads"));
        if (rd_uint(&r, "cycle", (unsigned long long)k + 1, &cycle) != 0)
            return rd_close(&r, -1);
        if (cycle != (unsigned long long)k + 1)
            return rd_close(&r, rd_fail(&r, "cycle", "not the next cycle"));
        static const char *const col[4] = {"successes", "collisions", "timeouts", "steps"};
        for (int i = 0; i < 4; i++)
            if (rd_uint(&r, col[i], i < 3 ? UINT32_MAX : UINT64_MAX, &v[i]) != 0)
                return rd_close(&r, -1);
        c[k] = (summary_cycle_t){(uint32_t)v[0], (uint32_t)v[1], (uint32_t)v[2], v[3]};
        k++; /* the remaining columns are not the summary's */
    }
    if (got < 0)
        return rd_close(&r, -1);
    if (k == 0)
        return rd_close(&r, rd_fail(&r, "cycle", "no cycles"));
    *n = k;
    return rd_close(&r, 0);
}

/* The outcome named s, or -1. */
static int outcome_of(const char *s)
{
    static const rl_event_kind_t kinds[3] = {RL_EV_SUCCESS, RL_EV_OBSTACLE, RL_EV_NONE};
    for (int i = 0; i < 3; i++)
        if (!strcmp(s, eval_outcome_name(kinds[i])))
            return (int)kinds[i];
    return -1;
}

int csv_eval_read(const char *path, eval_start_t *st, eval_result_t *res, int max, int *n,
                  char *err, size_t errlen)
{
    rd_t r;
    if (rd_open(&r, path, CSV_EVAL_HEADER, err, errlen) != 0)
        return -1;
    int k = 0, got;
    while ((got = rd_row(&r)) == 1) {
        if (k == max)
            return rd_close(&r, rd_fail(&r, "start", "more rows than this build reads"));
        eval_start_t *e = &st[k];
        eval_result_t *o = &res[k];
        const char *name = rd_text(&r);
        const size_t len = name ? strlen(name) : 0;
        if (len == 0 || len >= sizeof e->name)
            return rd_close(&r, rd_fail(&r, "start", "a name of 1 to 15 characters"));
        memset(e->name, 0, sizeof e->name);
        memcpy(e->name, name, len);
        for (int j = 0; j < RLARM_JOINTS; j++) {
            char col[16];
            snprintf(col, sizeof col, "theta%d", j + 1);
            if (rd_double(&r, col, 0, &e->th[j]) != 0)
                return rd_close(&r, -1);
        }
        const char *label = rd_text(&r);
        if (!label || (strcmp(label, "reachable") != 0 && strcmp(label, "trapped") != 0))
            return rd_close(&r, rd_fail(&r, "label", "not reachable or trapped"));
        e->label = strcmp(label, "reachable") == 0 ? CS_REACHABLE : CS_TRAPPED;
        const char *out = rd_text(&r);
        const int kind = out ? outcome_of(out) : -1;
        if (kind < 0)
            return rd_close(&r, rd_fail(&r, "outcome", "not success, collision or timeout"));
        o->outcome = (rl_event_kind_t)kind;
        unsigned long long steps;
        if (rd_uint(&r, "steps", 1000000u, &steps) ||
            rd_double(&r, "arrival_speed", 1, &o->arrival_speed) ||
            rd_double(&r, "torque_change", 0, &o->torque_change) || rd_end(&r))
            return rd_close(&r, -1);
        o->steps = (int)steps;
        k++;
    }
    if (got < 0)
        return rd_close(&r, -1);
    *n = k;
    return rd_close(&r, 0);
}
