/*
 * geom.h - segment against axis-aligned rectangle, for the collision checks of
 * both arms. Two exact tests: the separating-axis one on a prepared segment
 * (geom_seg_t: no division), the two-link hot path of sim/arm.c; and clipping
 * (Liang-Barsky), the n-link arm of sim/arm_n.c, whose three-link results were
 * made with it (the two can differ in the last bit on a touching link, so
 * switching it would move those results).
 */
#ifndef RLARM_GEOM_H
#define RLARM_GEOM_H

#include <math.h>
#include "sim/scenario.h"

/* Checks from prev (excluded) to cur (included) of a motion whose points move at
 * most bound, so that no link point moves more than check_step between two of them
 * (both arms). */
static inline int geom_checks(const scenario_t *s, double bound)
{
    if (bound <= s->check_step)
        return 1;
    if (!(bound < 1e5 * s->check_step))
        return 1; /* NaN or a blown-up state: the limit check at cur catches it */
    return (int)ceil(bound / s->check_step);
}

/* A link as the segment from a along d (to a + d), with |d| and its bounding box. */
typedef struct {
    double a[2], d[2], ad[2], lo[2], hi[2];
} geom_seg_t;

static inline geom_seg_t geom_seg_of(const double a[2], const double b[2])
{
    geom_seg_t g;
    for (int i = 0; i < 2; i++) {
        g.a[i] = a[i];
        g.d[i] = b[i] - a[i];
        g.ad[i] = fabs(g.d[i]);
        g.lo[i] = a[i] < b[i] ? a[i] : b[i];
        g.hi[i] = a[i] < b[i] ? b[i] : a[i];
    }
    return g;
}

/* 1 when some point of segment g lies inside or on the closed rectangle r. The
 * separating-axis test, exact for a segment and a rectangle: they meet unless the
 * bounding boxes are apart (which settles almost every test) or the segment's line
 * leaves all of r on one side (|cross(d, centre - a)| > r's half extent along the
 * line's normal). No division, unlike clipping. */
static inline int geom_seg_hits(const geom_seg_t *g, const scn_rect_t *r)
{
    if (g->hi[0] < r->x0 || g->lo[0] > r->x1 || g->hi[1] < r->y0 || g->lo[1] > r->y1)
        return 0;
    const double cx = 0.5 * (r->x0 + r->x1) - g->a[0], cy = 0.5 * (r->y0 + r->y1) - g->a[1];
    const double hx = 0.5 * (r->x1 - r->x0), hy = 0.5 * (r->y1 - r->y0);
    return fabs(g->d[0] * cy - g->d[1] * cx) <= hx * g->ad[1] + hy * g->ad[0];
}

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
