/* csv.c - the CSV files of a run (see csv.h). */
#include "io/csv.h"

#include <errno.h>
#include <string.h>
#include <unistd.h>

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
    char tmp[1200], line[1024];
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
    char path[1100];
    snprintf(path, sizeof path, "%s/eval.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        return -1;
    }
    fputs("start,", f);
    for (int j = 1; j <= RLARM_JOINTS; j++)
        fprintf(f, "theta%d,", j);
    fputs("label,outcome,steps,arrival_speed,torque_change\n", f);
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
