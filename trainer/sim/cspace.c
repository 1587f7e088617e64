/*
 * cspace.c - the configuration-space map (see cspace.h): a collision test at
 * every cell centre, then a breadth-first flood fill (neighbours differ by one
 * cell in one joint) from the destination's cells. Iterative, with a fixed-size
 * queue.
 */
#include "sim/cspace.h"

#include "sim/arm.h"

/* The fill's queue of cell indices. Every cell enters at most once (it is
 * labelled when queued), so CSPACE_CELLS entries suffice. File scope: too much for
 * a stack, and cspace_build is not meant to run in two threads. */
static int cs_queue[CSPACE_CELLS];

static double cell_width(const cspace_t *m, int j)
{
    return (m->th_max[j] - m->th_min[j]) / CSPACE_N;
}

void cspace_centre(const cspace_t *m, int c, double th[RLARM_JOINTS])
{
    for (int j = RLARM_JOINTS - 1; j >= 0; j--, c /= CSPACE_N)
        th[j] = m->th_min[j] + (c % CSPACE_N + 0.5) * cell_width(m, j);
}

static void label_cells(cspace_t *m, const scenario_t *s)
{
    m->n_free = 0;
    for (int c = 0; c < CSPACE_CELLS; c++) {
        double th[RLARM_JOINTS];
        rl_event_t ev;
        cspace_centre(m, c, th);
        int blocked = arm_collides(s, th, &ev);
        m->cell[c] = (unsigned char)(blocked ? CS_BLOCKED : CS_TRAPPED);
        m->n_free += !blocked;
    }
}

/* Queues cell c if it is free but not yet reached. */
static int visit(cspace_t *m, int c, int tail)
{
    if (m->cell[c] != CS_TRAPPED)
        return tail;
    m->cell[c] = CS_REACHABLE;
    m->n_reachable++;
    cs_queue[tail] = c;
    return tail + 1;
}

static void flood(cspace_t *m, int tail)
{
    for (int head = 0; head < tail; head++) {
        const int c = cs_queue[head];
        for (int j = RLARM_JOINTS - 1, stride = 1, r = c; j >= 0; j--, stride *= CSPACE_N) {
            const int i = r % CSPACE_N;
            r /= CSPACE_N;
            if (i > 0)
                tail = visit(m, c - stride, tail);
            if (i + 1 < CSPACE_N)
                tail = visit(m, c + stride, tail);
        }
    }
}

int cspace_index(const cspace_t *m, const double th[RLARM_JOINTS])
{
    int c = 0;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        double u = (th[j] - m->th_min[j]) / cell_width(m, j);
        if (!(u >= 0.0 && u < CSPACE_N))
            return -1;
        c = c * CSPACE_N + (int)u;
    }
    return c;
}

/* The fill's first cells: those of D's IK solutions (two joints), or every free
 * cell whose centre has the tip within tol of D. */
static int seed_cells(cspace_t *m, const scenario_t *s)
{
    int tail = 0;
#if RLARM_JOINTS == 2
    double sol[2][2];
    if (arm_ik(s, s->dest, sol) >= 0) {
        for (int k = 0; k < 2; k++) {
            int c = cspace_index(m, sol[k]);
            if (c >= 0)
                tail = visit(m, c, tail);
        }
    }
#else
    for (int c = 0; c < CSPACE_CELLS; c++) {
        double th[RLARM_JOINTS];
        cspace_centre(m, c, th);
        if (m->cell[c] == CS_TRAPPED && arm_at_dest(s, th))
            tail = visit(m, c, tail);
    }
#endif
    return tail;
}

void cspace_build(cspace_t *m, const scenario_t *s)
{
    for (int j = 0; j < RLARM_JOINTS; j++) {
        m->th_min[j] = s->th_min[j];
        m->th_max[j] = s->th_max[j];
    }
    label_cells(m, s);
    cspace_set_dest(m, s);
}

void cspace_set_dest(cspace_t *m, const scenario_t *s)
{
    for (int c = 0; c < CSPACE_CELLS; c++)
        if (m->cell[c] == CS_REACHABLE)
            m->cell[c] = CS_TRAPPED;
    m->n_reachable = 0;
    flood(m, seed_cells(m, s));
}

cs_label_t cspace_label(const cspace_t *m, const double th[RLARM_JOINTS])
{
    const int c = cspace_index(m, th);
    return c < 0 ? CS_BLOCKED : (cs_label_t)m->cell[c];
}
