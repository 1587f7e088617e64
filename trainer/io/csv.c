/* csv.c - the CSV files of a run (see csv.h). */
#include "io/csv.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "io/crc32.h"

int csv_log_create(fio_file_t *log, const char *path, char *err, size_t errlen)
{
    /* The header goes into a new file that replaces any old log at once; the rows
     * are then appended to it. */
    if (fio_write_file(path, CSV_LOG_HEADER, sizeof CSV_LOG_HEADER - 1, err, errlen) != 0 ||
        fio_open(log, path, FIO_APPEND, err, errlen) != 0)
        return -1;
    log->crc = crc32_ieee(0, CSV_LOG_HEADER, sizeof CSV_LOG_HEADER - 1);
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
    } else if (n != bytes || crc32_ieee(0, kept, n) != crc) {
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
    char path[1100];
    snprintf(path, sizeof path, "%s/eval.csv", dir);
    if (fio_open(&f, path, FIO_ATOMIC, err, errlen) != 0)
        return -1;
    fio_printf(&f, "start,theta1,theta2,label,outcome,steps,arrival_speed,torque_change\n");
    for (int i = 0; i < n; i++) {
        fio_printf(&f, "%s,%.6f,%.6f,%s,%s,%d,", st[i].name, st[i].th[0], st[i].th[1],
                   st[i].label == CS_REACHABLE ? "reachable" : "trapped",
                   eval_outcome_name(res[i].outcome), res[i].steps);
        if (res[i].outcome == RL_EV_SUCCESS)
            fio_printf(&f, "%.4f", res[i].arrival_speed);
        fio_printf(&f, ",%.4f\n", res[i].torque_change);
    }
    return fio_commit(&f, err, errlen);
}

const char csv_trace_header[] =
    "step,t,theta1,theta1dot,theta2,theta2dot,tau1,tau2,V,elbow_x,elbow_y,tip_x,tip_y,event\n";

void csv_trace_row(void *file, int step, double t, const arm_state_t *s, const double tau[2],
                   double v, const char *event)
{
    double elbow[2], tip[2];
    arm_fk(s->th, elbow, tip);
    fio_printf(file, "%d,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6f,%.6f,%.6f,%.6f,%s\n", step,
               t, s->th[0], s->thd[0], s->th[1], s->thd[1], tau[0], tau[1], v, elbow[0],
               elbow[1], tip[0], tip[1], event);
}
