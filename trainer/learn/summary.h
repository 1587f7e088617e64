/*
 * summary.h - the figures of a run beside the paper's: one definition, used by
 * `rlarm eval --summary` and `rlarm summary` (whose --json the Python tools read).
 *
 * Learning curve, over the n cycles of a training log (cycles 1-based):
 *   plateau        mean successes (and, apart, collisions) per cycle over the last
 *                  max(1, floor(n / 4)) cycles
 *   reached        the first cycle c >= w, w = min(SUMMARY_WINDOW, n), whose trailing
 *                  mean of successes over cycles c-w+1..c is within SUMMARY_TOL of the
 *                  plateau: |mean - plateau| <= SUMMARY_TOL * plateau; 0 = never
 *   best           the cycle with the most successes (the earliest on a tie)
 *   steps/trial    total steps / total trials over the last w cycles (the log's
 *                  own trial counts: successes + collisions + timeouts)
 * Evaluation: eval_tally (learn/eval.h) over every start of the set.
 */
#ifndef RLARM_SUMMARY_H
#define RLARM_SUMMARY_H

#include <stdint.h>

#define SUMMARY_WINDOW 5   /* cycles in the trailing mean and the steps-per-trial window */
#define SUMMARY_TOL 0.05   /* "within 5%" of the plateau */

/* One cycle of the training log: the counts the summary uses. */
typedef struct {
    uint32_t successes, collisions, timeouts; /* trials by outcome */
    uint64_t steps;                           /* control steps of the cycle */
} summary_cycle_t;

/* The learning-curve figures of a log (see the top of this file). */
typedef struct {
    int cycles;                  /* n */
    int tail;                    /* cycles in the plateau */
    double plateau_s, plateau_c; /* mean successes, collisions per cycle there */
    int reached;                 /* 1-based cycle, or 0: never */
    int best;                    /* 1-based cycle of the most successes */
    uint32_t best_s, best_c;     /* its successes and collisions */
    int window;                  /* cycles of the steps-per-trial window (the last ones) */
    double steps_per_trial;      /* over that window */
} curve_summary_t;

/* The figures of cycles c[0..n), n >= 1. */
void curve_summarize(const summary_cycle_t *c, int n, curve_summary_t *out);

/* The paper's figures for a preset (PAPER-NOTES), to set beside ours. */
typedef struct {
    const char *preset;          /* "case1", "case2" */
    const char *title;           /* "Case 1 (0.25 rad)" */
    double plateau_s, plateau_c; /* approximate, read off its Figures 4 and 8 */
    int reached;                 /* about, cycles */
    int best;                    /* best cycle and its counts */
    uint32_t best_s, best_c;
    double steps_per_trial;      /* about, at cycle 200 */
    int motion_steps[2];         /* Section 8.4's motions 1 and 2, steps; 0 = not given */
} paper_figures_t;

/* The paper's figures for preset name, or NULL when the paper has none. */
const paper_figures_t *summary_paper(const char *preset);

#endif /* RLARM_SUMMARY_H */
