/*
 * nlink.c - the planar n-link arm (see nlink.h for the frame and the equations).
 *
 * Every evaluation takes sin/cos of each absolute angle once (trig_sincos: the
 * same bits on every machine), builds H and the right-hand side in absolute
 * angles, solves H phiddot = rhs by Cholesky (H is symmetric positive definite)
 * and maps phiddot back to joint accelerations.
 */
#include "sim/nlink.h"

#include <math.h>
#include <string.h>
#include "sim/trig.h"

/* Appendix A.3's constants (sim/arm.h has the same ones for the fast 2-link code). */
#define PAPER_M1 1.6
#define PAPER_M2 0.6
#define PAPER_M3 0.3
#define PAPER_M4 0.5
#define PAPER_L1 0.23
#define PAPER_L2 0.25
#define PAPER_L3 0.05
#define PAPER_G 9.81

/* d's link count, bounded by the arrays (nlink_prepare gives 1..NLINK_MAX): every
 * loop below stays inside them whatever d holds. */
static int links_of(const nlink_dyn_t *d)
{
    return d->n >= 0 && d->n <= NLINK_MAX ? d->n : 0;
}

/* A uniform rod of mass m and length l as link k. */
static void uniform_link(nlink_arm_t *a, int k, double l, double m)
{
    a->l[k] = l;
    a->m[k] = m;
    a->com[k] = 0.5 * l;
    a->inertia[k] = m * l * l / 12.0;
}

static void add_point(nlink_arm_t *a, int link, double s, double m)
{
    nlink_point_t p = {link, s, m};
    a->pt[a->n_points++] = p;
}

void nlink_paper_arm(nlink_arm_t *a)
{
    memset(a, 0, sizeof *a);
    a->n = 2;
    a->g = PAPER_G;
    uniform_link(a, 0, PAPER_L1, PAPER_M1);
    uniform_link(a, 1, PAPER_L2, PAPER_M2);
    add_point(a, 1, PAPER_L2, PAPER_M3);
    add_point(a, 1, -PAPER_L3, PAPER_M4);
    a->tau_max[0] = a->tau_max[1] = 20.0;
}

void nlink_three_arm(nlink_arm_t *a)
{
    memset(a, 0, sizeof *a);
    a->n = 3;
    a->g = PAPER_G;
    uniform_link(a, 0, 0.23, PAPER_M1);
    uniform_link(a, 1, 0.15, PAPER_M2 * 0.15 / PAPER_L2);
    uniform_link(a, 2, 0.10, PAPER_M2 * 0.10 / PAPER_L2);
    add_point(a, 1, 0.0, PAPER_M4);
    add_point(a, 2, 0.10, PAPER_M3);
    a->tau_max[0] = 20.0;
    a->tau_max[1] = 5.0;
    a->tau_max[2] = 1.5;
}

/* Total mass, first and second moment about the proximal joint of each link. */
static void moments(const nlink_arm_t *a, double mass[NLINK_MAX], double first[NLINK_MAX],
                    double second[NLINK_MAX])
{
    for (int k = 0; k < NLINK_MAX; k++)
        mass[k] = first[k] = second[k] = 0.0;
    for (int k = 0; k < a->n && k < NLINK_MAX; k++) {
        mass[k] = a->m[k];
        first[k] = a->m[k] * a->com[k];
        second[k] = a->inertia[k] + a->m[k] * a->com[k] * a->com[k];
    }
    for (int p = 0; p < a->n_points && p < NLINK_MAX_POINTS; p++) {
        const nlink_point_t *q = &a->pt[p];
        if (q->link < 0 || q->link >= NLINK_MAX)
            continue; /* refused by nlink_check */
        mass[q->link] += q->m;
        first[q->link] += q->m * q->s;
        second[q->link] += q->m * q->s * q->s;
    }
}

int nlink_check(const nlink_arm_t *a)
{
    if (a->n < 1 || a->n > NLINK_MAX || a->n_points < 0 || a->n_points > NLINK_MAX_POINTS ||
        !(a->g >= 0.0))
        return -1;
    for (int p = 0; p < a->n_points; p++)
        if (a->pt[p].link < 0 || a->pt[p].link >= a->n || !(a->pt[p].m >= 0.0) ||
            !(fabs(a->pt[p].s) < 1e3))
            return -1;
    for (int k = 0; k < a->n; k++)
        if (!(a->l[k] > 0.0 && a->m[k] >= 0.0 && a->inertia[k] >= 0.0 && a->tau_max[k] > 0.0 &&
              fabs(a->com[k]) < 1e3))
            return -1;
    double mass[NLINK_MAX], first[NLINK_MAX], second[NLINK_MAX];
    moments(a, mass, first, second);
    for (int k = 0; k < a->n; k++)
        if (!(second[k] > 0.0))
            return -1; /* a link without inertia about its joint: H is singular */
    return 0;
}

void nlink_prepare(const nlink_arm_t *a, nlink_dyn_t *d)
{
    double mass[NLINK_MAX], first[NLINK_MAX], second[NLINK_MAX], out[NLINK_MAX + 1];
    /* a is nlink_check'ed; the bound keeps every index inside the arrays regardless */
    const int n = a->n >= 1 && a->n <= NLINK_MAX ? a->n : 0;
    moments(a, mass, first, second);
    memset(d, 0, sizeof *d);
    d->n = n;
    out[n] = 0.0; /* mass beyond link k */
    for (int k = n - 1; k >= 0; k--)
        out[k] = out[k + 1] + mass[k];
    for (int k = 0; k < n; k++) {
        const double gk = first[k] + a->l[k] * out[k + 1];
        d->l[k] = a->l[k];
        d->gg[k] = a->g * gk;
        d->c[k][k] = second[k] + a->l[k] * a->l[k] * out[k + 1];
        for (int i = 0; i < k; i++)
            d->c[i][k] = d->c[k][i] = a->l[i] * gk;
    }
}

void nlink_abs(const nlink_dyn_t *d, const nlink_state_t *s, double phi[NLINK_MAX],
               double phid[NLINK_MAX])
{
    phi[0] = s->th[0];
    phid[0] = s->thd[0];
    for (int k = 1; k < links_of(d); k++) {
        phi[k] = phi[k - 1] - s->th[k];
        phid[k] = phid[k - 1] - s->thd[k];
    }
}

void nlink_points_sc(const nlink_dyn_t *d, const double sphi[NLINK_MAX],
                     const double cphi[NLINK_MAX], double p[NLINK_MAX + 1][2])
{
    p[0][0] = p[0][1] = 0.0;
    for (int k = 0; k < links_of(d); k++) {
        p[k + 1][0] = p[k][0] + d->l[k] * sphi[k];
        p[k + 1][1] = p[k][1] - d->l[k] * cphi[k];
    }
}

void nlink_fk(const nlink_dyn_t *d, const double th[NLINK_MAX], double p[NLINK_MAX + 1][2])
{
    double phi = 0.0, sphi[NLINK_MAX], cphi[NLINK_MAX];
    for (int k = 0; k < links_of(d); k++) {
        phi = k == 0 ? th[0] : phi - th[k];
        trig_sincos(phi, &sphi[k], &cphi[k]);
    }
    nlink_points_sc(d, sphi, cphi, p);
}

double nlink_energy(const nlink_dyn_t *d, const nlink_state_t *s)
{
    double phi[NLINK_MAX], phid[NLINK_MAX], e = 0.0;
    nlink_abs(d, s, phi, phid);
    for (int i = 0; i < links_of(d); i++) {
        e -= d->gg[i] * cos(phi[i]);
        for (int j = 0; j < links_of(d); j++)
            e += 0.5 * d->c[i][j] * cos(phi[i] - phi[j]) * phid[i] * phid[j];
    }
    return e;
}

void nlink_accel(const nlink_dyn_t *d, const nlink_state_t *s, const double tau[NLINK_MAX],
                 double acc[NLINK_MAX])
{
    const int n = links_of(d);
    double phi[NLINK_MAX], phid[NLINK_MAX], sp[NLINK_MAX], cp[NLINK_MAX];
    double h[NLINK_MAX][NLINK_MAX], b[NLINK_MAX];
    nlink_abs(d, s, phi, phid);
    for (int k = 0; k < n; k++)
        trig_sincos(phi[k], &sp[k], &cp[k]);
    for (int i = 0; i < n; i++) {
        /* Q_i: tau_i acts on link i in theta_i's sense (+phi for the first
         * joint, -phi for the others), tau_{i+1} reacts on link i in +phi. */
        b[i] = (i == 0 ? tau[0] : -tau[i]) + (i + 1 < n ? tau[i + 1] : 0.0) - d->gg[i] * sp[i];
        h[i][i] = d->c[i][i];
        for (int j = 0; j < n; j++) {
            if (j == i)
                continue;
            const double sij = sp[i] * cp[j] - cp[i] * sp[j]; /* sin(phi_i - phi_j) */
            h[i][j] = d->c[i][j] * (cp[i] * cp[j] + sp[i] * sp[j]);
            b[i] -= d->c[i][j] * sij * phid[j] * phid[j];
        }
    }
    /* Cholesky H = L L^T in place (lower triangle), then the two triangular solves. */
    for (int j = 0; j < n; j++) {
        double djj = h[j][j];
        for (int k = 0; k < j; k++)
            djj -= h[j][k] * h[j][k];
        h[j][j] = sqrt(djj);
        for (int i = j + 1; i < n; i++) {
            double v = h[i][j];
            for (int k = 0; k < j; k++)
                v -= h[i][k] * h[j][k];
            h[i][j] = v / h[j][j];
        }
    }
    double y[NLINK_MAX] = {0.0}, x[NLINK_MAX] = {0.0};
    for (int i = 0; i < n; i++) {
        double v = b[i];
        for (int k = 0; k < i; k++)
            v -= h[i][k] * y[k];
        y[i] = v / h[i][i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double v = y[i];
        for (int k = i + 1; k < n; k++)
            v -= h[k][i] * x[k];
        x[i] = v / h[i][i];
    }
    /* theta_1 = phi_1, theta_k = phi_{k-1} - phi_k */
    acc[0] = x[0];
    for (int k = 1; k < n; k++)
        acc[k] = x[k - 1] - x[k];
}

void nlink_rk4(const nlink_dyn_t *d, nlink_state_t *s, const double tau[NLINK_MAX], double h)
{
    const int n = links_of(d);
    double k1[NLINK_MAX], k2[NLINK_MAX], k3[NLINK_MAX], k4[NLINK_MAX];
    nlink_state_t x2 = *s, x3 = *s, x4 = *s;
    const double hh = 0.5 * h;
    nlink_accel(d, s, tau, k1);
    for (int j = 0; j < n; j++) {
        x2.th[j] = s->th[j] + hh * s->thd[j];
        x2.thd[j] = s->thd[j] + hh * k1[j];
    }
    nlink_accel(d, &x2, tau, k2);
    for (int j = 0; j < n; j++) {
        x3.th[j] = s->th[j] + hh * x2.thd[j];
        x3.thd[j] = s->thd[j] + hh * k2[j];
    }
    nlink_accel(d, &x3, tau, k3);
    for (int j = 0; j < n; j++) {
        x4.th[j] = s->th[j] + h * x3.thd[j];
        x4.thd[j] = s->thd[j] + h * k3[j];
    }
    nlink_accel(d, &x4, tau, k4);
    for (int j = 0; j < n; j++) {
        s->th[j] += h / 6.0 * (s->thd[j] + 2.0 * x2.thd[j] + 2.0 * x3.thd[j] + x4.thd[j]);
        s->thd[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}
