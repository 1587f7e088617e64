/*
 * cspace.h - the configuration-space map of a scenario: which configurations
 * (theta1, ..., theta_J) on a grid over the joint box are collision-free, and
 * which free ones are connected to the destination (2J-connected flood fill).
 * Starts in the other free components are trapped: they can only time out
 * (paper, footnote 9). Two joints: the fill starts from the cells of D's two IK
 * solutions; more joints: from every free cell whose centre puts the tip within
 * tol of D (the IK solutions are then a 1-D family).
 */
#ifndef RLARM_CSPACE_H
#define RLARM_CSPACE_H

#include "sim/scenario.h"

/* grid cells per joint over the joint box: 240 x 240, or 100^3 for three joints */
#define CSPACE_N (RLARM_JOINTS == 2 ? 240 : 100)
#define CSPACE_CELLS (RLARM_JOINTS == 2 ? 240 * 240 : 100 * 100 * 100)

typedef enum {
    CS_BLOCKED = 0,  /* an obstacle or a limit: not a start */
    CS_TRAPPED = 1,  /* free, not connected to the destination */
    CS_REACHABLE = 2 /* free and connected to an IK solution of D */
} cs_label_t;

typedef struct {
    unsigned char cell[CSPACE_CELLS];       /* cs_label_t of each cell (centre sampled),
                                               index sum_j i_j N^(J-1-j): theta1 slowest */
    double th_min[RLARM_JOINTS], th_max[RLARM_JOINTS]; /* the joint box the grid covers, rad */
    int n_free, n_reachable;                /* cell counts */
} cspace_t;

/* Build the map of s (collision test at each cell centre, then the flood fill). */
void cspace_build(cspace_t *m, const scenario_t *s);

/* The map of m's scenario for s's destination: the free cells as they are (s has m's
 * joint box and obstacles), the flood fill again from s->dest. cspace_build's map for
 * s, without the collision tests (the goal evaluation labels a pair per D). */
void cspace_set_dest(cspace_t *m, const scenario_t *s);

/* The label of the cell holding configuration th; CS_BLOCKED outside the box. */
cs_label_t cspace_label(const cspace_t *m, const double th[RLARM_JOINTS]);

/* The cell index of th, or -1 outside the box. */
int cspace_index(const cspace_t *m, const double th[RLARM_JOINTS]);

/* The centre th of cell index c. */
void cspace_centre(const cspace_t *m, int c, double th[RLARM_JOINTS]);

#endif /* RLARM_CSPACE_H */
