/* summary.c - a run's figures beside the paper's (definitions in summary.h). */
#include "learn/summary.h"

#include <math.h>
#include <string.h>

void curve_summarize(const summary_cycle_t *c, int n, curve_summary_t *out)
{
    memset(out, 0, sizeof *out);
    out->cycles = n;
    out->tail = n >= 4 ? n / 4 : 1;
    double s = 0.0, k = 0.0;
    for (int i = n - out->tail; i < n; i++) {
        s += c[i].successes;
        k += c[i].collisions;
    }
    out->plateau_s = s / out->tail;
    out->plateau_c = k / out->tail;
    const int w = n < SUMMARY_WINDOW ? n : SUMMARY_WINDOW;
    double sum = 0.0; /* successes of the w cycles ending at cycle i + 1 */
    for (int i = 0; i < n; i++) {
        sum += c[i].successes;
        if (i >= w)
            sum -= c[i - w].successes;
        if (!out->reached && i + 1 >= w &&
            fabs(sum / w - out->plateau_s) <= SUMMARY_TOL * out->plateau_s)
            out->reached = i + 1;
        if (c[i].successes > c[out->best].successes)
            out->best = i;
    }
    out->best_s = c[out->best].successes;
    out->best_c = c[out->best].collisions;
    out->best++;
    double steps = 0.0, trials = 0.0;
    for (int i = n - w; i < n; i++) {
        steps += (double)c[i].steps;
        trials += (double)c[i].successes + c[i].collisions + c[i].timeouts;
    }
    out->window = w;
    out->steps_per_trial = trials > 0.0 ? steps / trials : 0.0;
}

static const paper_figures_t paper[2] = {
    {"case1", "Case 1 (0.25 rad)", 3000, 1600, 60, 114, 3461, 1473, 20, {0, 0}},
    {"case2", "Case 2 (0.125 rad)", 4100, 700, 60, 113, 4394, 369, 23, {33, 44}},
};

const paper_figures_t *summary_paper(const char *preset)
{
    for (int i = 0; i < 2; i++)
        if (!strcmp(preset, paper[i].preset))
            return &paper[i];
    return NULL;
}
