/* csv.c - the CSV files of a run (see csv.h). */
#include "io/csv.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "io/numlist.h"
#include "io/path.h"
#include "rlarm_ctrl.h"

int csv_log_create(fio_file_t *log, const char *path, char *err, size_t errlen)
{
    /* The header goes into a new file that replaces any old log at once; the rows
     * are then appended to it. */
    if (fio_write_file(path, CSV_LOG_HEADER, sizeof CSV_LOG_HEADER - 1, err, errlen) != 0 ||
        fio_open(log, path, FIO_APPEND, err, errlen) != 0)
        return -1;
    log->crc = ctrl_crc32(0, CSV_LOG_HEADER, sizeof CSV_LOG_HEADER - 1);
    log->bytes = sizeof CSV_LOG_HEADER - 1;
    return 0;
}

int csv_log_row(fio_file_t *log, uint32_t cycle, const train_stats_t *s, double wall,
                char *err, size_t errlen)
{
    const double trials = s->trials ? (double)s->trials : 1.0;
    fio_printf(log, "%u,%u,%u,%u,%llu,%.6f,%u,%u,%u,%.6f,%.3f\n", cycle, s->successes,
               s->obstacle_hits + s->limit_hits, s->timeouts, (unsigned long long)s->steps,
               s->return_sum / trials, s->obstacle_hits, s->limit_hits, s->speed_penalties,
               s->successes ? s->arrival_speed_sum / s->successes : 0.0, wall);
    return fio_flush(log, 0, err, errlen);
}

/* Why log row `line` (len bytes, newline included when present) cannot be the row
 * of cycle `cycle`, or NULL. A row is 11 comma-separated fields: cycle, then 9
 * numbers, then wall_s. */
static const char *row_fault(const char *line, size_t len, uint32_t cycle, char *why,
                             size_t whylen)
{
    if (strlen(line) != len)
        return "a NUL byte inside the row";
    if (len == 0 || line[len - 1] != '\n')
        return "torn: the row has no end of line";
    int fields = 1;
    for (size_t i = 0; i + 1 < len; i++)
        fields += line[i] == ',';
    if (fields != 11) {
        snprintf(why, whylen, "%d fields, a row has 11 (fused or torn rows?)", fields);
        return why;
    }
    const char *p = line;
    for (int k = 0; k < 11; k++) {
        char *end;
        errno = 0;
        const double v = strtod(p, &end);
        if (end == p || errno != 0 || *end != (k < 10 ? ',' : '\n') || *p == ' ' ||
            (k == 0 && *p == '-')) {
            snprintf(why, whylen, "field %d is not a number", k + 1);
            return why;
        }
        if (k == 0 && v != (double)cycle) {
            snprintf(why, whylen, "the row of cycle %.0f where cycle %u belongs (duplicated or "
                                  "out of order)", v, cycle);
            return why;
        }
        p = end + 1;
    }
    return NULL;
}

int csv_log_resume(const char *path, uint32_t cycles, uint64_t bytes, uint32_t crc,
                   fio_file_t *log, char *err, size_t errlen)
{
    FILE *in = fio_open_read(path, "r", err, errlen);
    if (!in)
        return -1;
    char *line = NULL, *kept = NULL, why[120];
    size_t cap = 0, n = 0, room = 0;
    uint32_t rows = 0;
    const char *bad = NULL;
    for (uint32_t k = 0; k <= cycles && !bad; k++) {
        errno = 0;
        const ssize_t len = getline(&line, &cap, in);
        if (len < 0) {
            bad = ferror(in) ? strerror(errno) : NULL;
            break;
        }
        bad = k == 0 ? (strcmp(line, CSV_LOG_HEADER) ? "not the log's header line" : NULL)
                     : row_fault(line, (size_t)len, k, why, sizeof why);
        if (bad) {
            snprintf(err, errlen, "%s:%u: %s", path, k + 1, bad);
            break;
        }
        if (n + (size_t)len > room) {
            room = 2 * (n + (size_t)len);
            char *p = realloc(kept, room);
            if (!p) {
                bad = "out of memory";
                snprintf(err, errlen, "%s: out of memory", path);
                break;
            }
            kept = p;
        }
        memcpy(kept + n, line, (size_t)len);
        n += (size_t)len;
        rows = k;
    }
    fclose(in);
    free(line);
    int rc = -1;
    if (bad) {
        /* err is set */
    } else if (rows < cycles) {
        snprintf(err, errlen, "%s: has %u rows, the checkpoint needs %u", path, rows, cycles);
    } else if (n != bytes || ctrl_crc32(0, kept, n) != crc) {
        snprintf(err, errlen, "%s: lines 1-%u are not the rows the checkpoint was written "
                              "after (another run's log, or edited)", path, cycles + 1);
    } else if (fio_write_file(path, kept, n, err, errlen) == 0 &&
               fio_open(log, path, FIO_APPEND, err, errlen) == 0) {
        log->crc = crc;
        log->bytes = n;
        rc = 0;
    }
    free(kept);
    return rc;
}

int csv_eval_write(const char *dir, const eval_start_t *st, const eval_result_t *res, int n,
                   char *err, size_t errlen)
{
    static fio_file_t f;
    char path[IO_PATH_MAX];
    snprintf(path, sizeof path, "%s/eval.csv", dir);
    if (fio_open(&f, path, FIO_ATOMIC, err, errlen) != 0)
        return -1;
    fio_printf(&f, "%s", CSV_EVAL_HEADER);
    for (int i = 0; i < n; i++) {
        fio_printf(&f, "%s,", st[i].name);
        for (int j = 0; j < RLARM_JOINTS; j++)
            fio_printf(&f, "%.6f,", st[i].th[j]);
#if RLARM_GOAL_INPUTS > 0
        fio_printf(&f, "%.6f,%.6f,%.6f,%.6f,%d,", st[i].dest[0], st[i].dest[1], st[i].first[0],
                   st[i].first[1], st[i].jump);
#endif
        fio_printf(&f, "%s,%s,%d,", st[i].label == CS_REACHABLE ? "reachable" : "trapped",
                eval_outcome_name(res[i].outcome), res[i].steps);
        if (res[i].outcome == RL_EV_SUCCESS)
            fio_printf(&f, "%.4f", res[i].arrival_speed);
        fio_printf(&f, ",%.4f\n", res[i].torque_change);
    }
    return fio_commit(&f, err, errlen);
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
    fio_file_t *file = c->file;
    double p[RLARM_JOINTS + 1][2];
    arm_points(c->scn, s->th, p);
    fio_printf(file, "%d,%.6f", step, t);
    for (int j = 0; j < RLARM_JOINTS; j++)
        fio_printf(file, ",%.9g,%.9g", s->th[j], s->thd[j]);
    for (int j = 0; j < RLARM_JOINTS; j++)
        fio_printf(file, ",%.9g", tau[j]);
    fio_printf(file, ",%.9g", v);
    for (int j = 1; j <= RLARM_JOINTS; j++)
        fio_printf(file, ",%.6f,%.6f", p[j][0], p[j][1]);
    fio_printf(file, ",%s\n", event);
}

/* ---- reading back --------------------------------------------------------- */

/* A reader of one CSV file: the line being read and where it is. */
typedef struct {
    FILE *f;
    const char *path;
    char *line;  /* getline's buffer */
    size_t cap;  /* its size */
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

/* Close the reader; returns rc. */
static int rd_close(rd_t *r, int rc)
{
    fclose(r->f);
    free(r->line);
    return rc;
}

/* The next line into r->line, any length, clean text (fio_text_line), its ending
 * removed: 1, 0 at the end, -1 after the message. */
static int rd_line(rd_t *r)
{
    char why[120];
    errno = 0;
    const ssize_t got = getline(&r->line, &r->cap, r->f);
    if (got < 0)
        return ferror(r->f) ? rd_fail(r, "line", strerror(errno)) : 0;
    size_t len = (size_t)got;
    const char *bad = fio_text_line(r->line, &len, r->row == 1, why, sizeof why);
    if (bad)
        return rd_fail(r, "line", bad);
    r->line[strcspn(r->line, "\r\n")] = '\0';
    r->p = r->line;
    return 1;
}

/* Open path (a regular file) and check its header line. 0, or -1 with a message. */
static int rd_open(rd_t *r, const char *path, const char *header, char *err, size_t errlen)
{
    r->path = path;
    r->row = 1;
    r->err = err;
    r->errlen = errlen;
    r->line = NULL;
    r->cap = 0;
    if (!(r->f = fio_open_read(path, "r", err, errlen)))
        return -1;
    const int got = rd_line(r); /* the header line, its newline removed */
    const size_t hlen = strlen(header) - 1;
    if (got <= 0 || strlen(r->line) != hlen || strncmp(r->line, header, hlen) != 0) {
        if (got >= 0) /* else rd_line said why */
            snprintf(err, errlen, "%s:1: header is not %.*s", path, (int)hlen, header);
        return rd_close(r, -1);
    }
    return 0;
}

/* The next row into r->line: 1, 0 at the end, -1 after the message. */
static int rd_row(rd_t *r)
{
    r->row++;
    const int got = rd_line(r);
    if (got == 0)
        r->row--;
    return got;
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
#if RLARM_GOAL_INPUTS > 0
        unsigned long long jump;
        if (rd_double(&r, "dest_x", 0, &e->dest[0]) || rd_double(&r, "dest_y", 0, &e->dest[1]) ||
            rd_double(&r, "first_x", 0, &e->first[0]) ||
            rd_double(&r, "first_y", 0, &e->first[1]) || rd_uint(&r, "jump", 1000000u, &jump))
            return rd_close(&r, -1);
        e->jump = (int)jump;
#endif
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
