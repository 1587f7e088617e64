/*
 * cspace.h - the configuration-space map of a scenario: which (theta1, theta2)
 * are collision-free, and which free ones are connected to the destination's
 * inverse-kinematics solutions (4-connected flood fill on a grid). Starts in the
 * other free components are trapped: they can only time out (paper, footnote 9).
 */
#ifndef RLARM_CSPACE_H
#define RLARM_CSPACE_H

#include "sim/scenario.h"

#define CSPACE_N 240 /* grid cells per joint over the joint box */

typedef enum {
    CS_BLOCKED = 0,  /* an obstacle or a limit: not a start */
    CS_TRAPPED = 1,  /* free, not connected to the destination */
    CS_REACHABLE = 2 /* free and connected to an IK solution of D */
} cs_label_t;

typedef struct {
    unsigned char cell[CSPACE_N][CSPACE_N]; /* cs_label_t of cell [i1][i2] (centre sampled) */
    double th_min[2], th_max[2];            /* the joint box the grid covers, rad */
    int n_free, n_reachable;                /* cell counts */
} cspace_t;

/* Build the map of s (collision test at each cell centre, then flood fill from
 * the cells of both IK solutions of s->dest). */
void cspace_build(cspace_t *m, const scenario_t *s);

/* The label of the cell holding (th1, th2); CS_BLOCKED outside the box. */
cs_label_t cspace_label(const cspace_t *m, double th1, double th2);

#endif /* RLARM_CSPACE_H */
