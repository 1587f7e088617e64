/* report.c - a run's figures as text or JSON (see report.h). */
#include "app/report.h"

#include <string.h>

#include "io/csv.h"
#include "io/path.h"

int report_read_log(report_t *r, summary_cycle_t *c, int max, char *err, size_t errlen)
{
    char path[IO_PATH_MAX];
    int n = 0;
    snprintf(path, sizeof path, "%s/log.csv", r->dir);
    if (csv_log_read(path, c, max, &n, err, errlen) != 0)
        return -1;
    curve_summarize(c, n, &r->curve);
    r->has_curve = 1;
    return 0;
}

void report_set_eval(report_t *r, const eval_start_t *st, const eval_result_t *res, int n)
{
    eval_tally(st, res, n, 1, &r->reach);
    eval_tally(st, res, n, 0, &r->all);
    r->starts = st;
    r->results = res;
    r->n = n;
    r->has_eval = 1;
}

static void tally_text(FILE *f, const char *what, const eval_tally_t *t)
{
    const double n = t->n ? t->n : 1;
    fprintf(f, "%-16s %5d starts  success %6.2f%%  collision %6.2f%%  timeout %6.2f%%", what,
            t->n, 100.0 * t->success / n, 100.0 * t->collision / n, 100.0 * t->timeout / n);
    if (t->success)
        fprintf(f, "  mean steps %.1f  arrival speed %.2f rad/s  torque change %.2f Nm/step",
                t->steps / t->success, t->speed / t->success, t->change / t->success);
    fputc('\n', f);
}

void report_eval_text(FILE *f, const report_t *r)
{
    char reach[24], all[24];
    const char *unit = r->unit ? r->unit : "starts";
    snprintf(reach, sizeof reach, "reachable %s", unit);
    snprintf(all, sizeof all, "all %s", unit);
    tally_text(f, reach, &r->reach);
    tally_text(f, all, &r->all);
}

void report_curve_text(FILE *f, const report_t *r)
{
    const curve_summary_t *c = &r->curve;
    const paper_figures_t *p = r->preset ? summary_paper(r->preset) : NULL;
    char ps[40] = "-", reached[24] = "never", best[40] = "-", steps[24] = "-";
    if (p) {
        snprintf(ps, sizeof ps, "~%.0f / ~%.0f", p->plateau_s, p->plateau_c);
        snprintf(best, sizeof best, "%d: %u, %u", p->best, p->best_s, p->best_c);
        snprintf(steps, sizeof steps, "~%.0f", p->steps_per_trial);
    }
    fprintf(f, "\ntraining (%d cycles)                  ours                  paper: %s\n",
            c->cycles, p ? p->title : "none for this preset");
    fprintf(f, "plateau successes / collisions    %7.0f / %-7.0f        %s\n", c->plateau_s,
            c->plateau_c, ps);
    if (c->reached)
        snprintf(reached, sizeof reached, "%d cycles", c->reached);
    fprintf(f, "plateau reached after             %7s                 ", reached);
    if (p)
        fprintf(f, "~%d cycles\n", p->reached);
    else
        fputs("-\n", f);
    fprintf(f, "best cycle: successes, collisions %4d: %u, %-8u      %s\n", c->best, c->best_s,
            c->best_c, best);
    fprintf(f, "steps per trial, last %d cycles    %7.1f                   %s\n", c->window,
            c->steps_per_trial, steps);
}

void report_json_str(FILE *f, const char *s)
{
    if (!s) {
        fputs("null", f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        const unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(f, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(f, "\\u%04x", ch);
        else
            fputc(ch, f);
    }
    fputc('"', f);
}

static void tally_json(FILE *f, const eval_tally_t *t)
{
    const double s = t->success ? t->success : 1;
    fprintf(f, "{\"starts\": %d, \"success\": %d, \"collision\": %d, \"timeout\": %d", t->n,
            t->success, t->collision, t->timeout);
    if (t->success)
        fprintf(f, ", \"steps_success\": %.9g, \"arrival_speed\": %.9g, \"torque_change\": %.9g",
                t->steps / s, t->speed / s, t->change / s);
    else
        fputs(", \"steps_success\": null, \"arrival_speed\": null, \"torque_change\": null", f);
    fputc('}', f);
}

void report_json(FILE *f, const report_t *r)
{
    fputs("{\"run\": ", f);
    report_json_str(f, r->dir);
    fputs(", \"preset\": ", f);
    report_json_str(f, r->preset);
    const curve_summary_t *c = &r->curve;
    fprintf(f, ",\n \"curve\": {\"cycles\": %d, \"tail\": %d, \"plateau_s\": %.9g, "
               "\"plateau_c\": %.9g, \"reached\": ",
            c->cycles, c->tail, c->plateau_s, c->plateau_c);
    if (c->reached)
        fprintf(f, "%d", c->reached);
    else
        fputs("null", f);
    fprintf(f, ", \"best\": %d, \"best_s\": %u, \"best_c\": %u, \"window\": %d, "
               "\"steps_per_trial\": %.9g},\n \"eval\": ",
            c->best, c->best_s, c->best_c, c->window, c->steps_per_trial);
    if (r->has_eval) {
        fputs("{\"reachable\": ", f);
        tally_json(f, &r->reach);
        fputs(", \"all\": ", f);
        tally_json(f, &r->all);
        fputs(", \"motions\": {", f);
        int first = 1;
        for (int i = 0; i < r->n; i++) {
            if (strncmp(r->starts[i].name, "motion", 6) != 0)
                continue;
            fprintf(f, "%s", first ? "" : ", ");
            report_json_str(f, r->starts[i].name);
            fprintf(f, ": {\"outcome\": \"%s\", \"steps\": %d}",
                    eval_outcome_name(r->results[i].outcome), r->results[i].steps);
            first = 0;
        }
        fputs("}}", f);
    } else {
        fputs("null", f);
    }
    const paper_figures_t *p = r->preset ? summary_paper(r->preset) : NULL;
    fputs(",\n \"paper\": ", f);
    if (p) {
        fputs("{\"title\": ", f);
        report_json_str(f, p->title);
        fprintf(f, ", \"plateau_s\": %.9g, \"plateau_c\": %.9g, \"reached\": %d, \"best\": %d, "
                   "\"best_s\": %u, \"best_c\": %u, \"steps_per_trial\": %.9g, \"motions\": {",
                p->plateau_s, p->plateau_c, p->reached, p->best, p->best_s, p->best_c,
                p->steps_per_trial);
        for (int m = 0, first = 1; m < 2; m++) {
            if (p->motion_steps[m]) {
                fprintf(f, "%s\"motion%d\": %d", first ? "" : ", ", m + 1, p->motion_steps[m]);
                first = 0;
            }
        }
        fputs("}}", f);
    } else {
        fputs("null", f);
    }
    fputs("}\n", f);
}
