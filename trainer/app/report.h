/* report.h - a run's figures as text beside the paper's, or as JSON: what
 * `rlarm eval --summary` and `rlarm summary` print (definitions: learn/summary.h). */
#ifndef RLARM_REPORT_H
#define RLARM_REPORT_H

#include <stdio.h>
#include "learn/eval.h"
#include "learn/summary.h"

/* A run as the summary sees it: its curve and, when it was evaluated, the tallies. */
typedef struct {
    const char *dir;              /* the run folder */
    const char *preset;           /* the tables' preset, or NULL when unknown */
    int has_curve;                /* 1 when DIR/log.csv was read */
    curve_summary_t curve;        /* its figures */
    int has_eval;                 /* 1 when there are evaluation results */
    eval_tally_t reach, all;      /* over the reachable starts, over all */
    const eval_start_t *starts;   /* the starts and results (for the motions) */
    const eval_result_t *results;
    int n;                        /* how many */
    const char *unit;             /* what the evaluation counts: "starts" (NULL) or "pairs" */
} report_t;

/* Fill r->curve from DIR/log.csv (buffer c of max cycles). 0, or -1 with a message. */
int report_read_log(report_t *r, summary_cycle_t *c, int max, char *err, size_t errlen);

/* Tally the n results of starts st into r. */
void report_set_eval(report_t *r, const eval_start_t *st, const eval_result_t *res, int n);

/* The evaluation's rates, two lines. */
void report_eval_text(FILE *f, const report_t *r);

/* The training figures beside the paper's. */
void report_curve_text(FILE *f, const report_t *r);

/* s as a JSON string (quoted, escaped), or null for NULL. */
void report_json_str(FILE *f, const char *s);

/* Everything as one JSON object (tools/summary.py reads it). */
void report_json(FILE *f, const report_t *r);

#endif /* RLARM_REPORT_H */
