/*
 * cspace.c - the configuration-space map (see cspace.h): a collision test at
 * every cell centre, then a breadth-first 4-connected flood fill from the cells
 * of the destination's IK solutions. Iterative, with a fixed-size queue.
 */
#include "sim/cspace.h"

#include "sim/arm.h"

#define CS_CELLS (CSPACE_N * CSPACE_N)

/* The fill's queue of cell indices i1 * N + i2. Every cell enters at most once
 * (it is labelled when queued), so N^2 entries suffice. File scope: 230 KB is
 * too much for a stack, and cspace_build is not meant to run in two threads. */
static int cs_queue[CS_CELLS];

static double cell_width(const cspace_t *m, int j)
{
    return (m->th_max[j] - m->th_min[j]) / CSPACE_N;
}

static void label_cells(cspace_t *m, const scenario_t *s)
{
    double w0 = cell_width(m, 0), w1 = cell_width(m, 1);
    m->n_free = 0;
    for (int i1 = 0; i1 < CSPACE_N; i1++) {
        for (int i2 = 0; i2 < CSPACE_N; i2++) {
            double th[2] = {m->th_min[0] + (i1 + 0.5) * w0, m->th_min[1] + (i2 + 0.5) * w1};
            rl_event_t ev;
            int blocked = arm_collides(s, th, &ev);
            m->cell[i1][i2] = (unsigned char)(blocked ? CS_BLOCKED : CS_TRAPPED);
            m->n_free += !blocked;
        }
    }
}

/* Queues cell (i1, i2) if it is inside the grid and free but not yet reached. */
static int visit(cspace_t *m, int i1, int i2, int tail)
{
    if (i1 < 0 || i1 >= CSPACE_N || i2 < 0 || i2 >= CSPACE_N ||
        m->cell[i1][i2] != CS_TRAPPED)
        return tail;
    m->cell[i1][i2] = CS_REACHABLE;
    m->n_reachable++;
    cs_queue[tail] = i1 * CSPACE_N + i2;
    return tail + 1;
}

static void flood(cspace_t *m, int tail)
{
    for (int head = 0; head < tail; head++) {
        int i1 = cs_queue[head] / CSPACE_N, i2 = cs_queue[head] % CSPACE_N;
        tail = visit(m, i1 - 1, i2, tail);
        tail = visit(m, i1 + 1, i2, tail);
        tail = visit(m, i1, i2 - 1, tail);
        tail = visit(m, i1, i2 + 1, tail);
    }
}

/* Grid index of angle th on joint j, or -1 outside the box. */
static int cell_index(const cspace_t *m, int j, double th)
{
    double u = (th - m->th_min[j]) / cell_width(m, j);
    if (!(u >= 0.0 && u < CSPACE_N))
        return -1;
    return (int)u;
}

void cspace_build(cspace_t *m, const scenario_t *s)
{
    double sol[2][2];
    int tail = 0;
    for (int j = 0; j < 2; j++) {
        m->th_min[j] = s->th_min[j];
        m->th_max[j] = s->th_max[j];
    }
    label_cells(m, s);
    m->n_reachable = 0;
    if (arm_ik(s, s->dest, sol) >= 0) {
        for (int k = 0; k < 2; k++) {
            int i1 = cell_index(m, 0, sol[k][0]), i2 = cell_index(m, 1, sol[k][1]);
            if (i1 >= 0 && i2 >= 0)
                tail = visit(m, i1, i2, tail);
        }
    }
    flood(m, tail);
}

cs_label_t cspace_label(const cspace_t *m, double th1, double th2)
{
    int i1 = cell_index(m, 0, th1), i2 = cell_index(m, 1, th2);
    if (i1 < 0 || i2 < 0)
        return CS_BLOCKED;
    return (cs_label_t)m->cell[i1][i2];
}
