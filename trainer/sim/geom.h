/*
 * geom.h - segment against axis-aligned rectangle, for the collision checks.
 * (sim/arm.c holds the same two functions for the fast two-link code; it is to
 * include this header once the arm.c speed work is merged.)
 */
#ifndef RLARM_GEOM_H
#define RLARM_GEOM_H

#include "sim/scenario.h"

/* Liang-Barsky: the part of the segment with p t <= q, t in [t0, t1]; 0 if empty. */
static inline int geom_lb_clip(double p, double q, double *t0, double *t1)
{
    if (p == 0.0)
        return q >= 0.0;
    double r = q / p;
    if (p < 0.0) {
        if (r > *t1)
            return 0;
        if (r > *t0)
            *t0 = r;
    } else {
        if (r < *t0)
            return 0;
        if (r < *t1)
            *t1 = r;
    }
    return 1;
}

/* 1 when some point of segment a-b lies inside or on the closed rectangle r. */
static inline int geom_seg_hits_rect(const double a[2], const double b[2], const scn_rect_t *r)
{
    /* bounding-box rejection first: it settles almost every test */
    if ((a[0] < r->x0 && b[0] < r->x0) || (a[0] > r->x1 && b[0] > r->x1) ||
        (a[1] < r->y0 && b[1] < r->y0) || (a[1] > r->y1 && b[1] > r->y1))
        return 0;
    double dx = b[0] - a[0], dy = b[1] - a[1];
    double t0 = 0.0, t1 = 1.0;
    return geom_lb_clip(-dx, a[0] - r->x0, &t0, &t1) && geom_lb_clip(dx, r->x1 - a[0], &t0, &t1) &&
           geom_lb_clip(-dy, a[1] - r->y0, &t0, &t1) && geom_lb_clip(dy, r->y1 - a[1], &t0, &t1);
}

/* Rectangle r grown by g on every side: holds every point within g of r. */
static inline scn_rect_t geom_grown(const scn_rect_t *r, double g)
{
    scn_rect_t q = {r->x0 - g, r->y0 - g, r->x1 + g, r->y1 + g};
    return q;
}

#endif /* RLARM_GEOM_H */
