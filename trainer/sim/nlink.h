/*
 * nlink.h - a planar arm of n rigid links (n = 1..NLINK_MAX) under gravity:
 * parameters, forward kinematics, energy, accelerations and RK4. Hosted
 * (trainer) code, double precision; the joint count is a run-time value, so one
 * build simulates the 2-link and the 3-link arm alike.
 *
 * Frame (PAPER-NOTES, extended link by link): shoulder at the origin, x right,
 * y up, gravity -y. theta_1 is link 1's angle from the downward vertical,
 * counter-clockwise positive; every further joint angle theta_k (k >= 2) is
 * relative to the previous link with theta2's sign: link k's absolute angle is
 *   phi_1 = theta_1,  phi_k = phi_{k-1} - theta_k,
 * and joint k+1 (the tip for k = n) is p_k = p_{k-1} + l_k (sin phi_k, -cos phi_k).
 * Joint torque tau_k acts on link k (and back on link k-1) in the sense of
 * theta_k: the joint torques are the generalized forces of (theta_1..theta_n).
 *
 * Dynamics only depend on each link's total mass M_k, its first moment S_k and
 * its second moment J_k about its proximal joint (link, centre of mass, inertia
 * and point masses together). With G_k = S_k + l_k sum_{i>k} M_i, in absolute
 * angles
 *   K = 1/2 sum_ij H_ij phidot_i phidot_j,   H_kk = J_k + l_k^2 sum_{i>k} M_i,
 *   H_ij = l_i G_j cos(phi_i - phi_j) (i < j, symmetric),
 *   V = -g sum_k G_k cos phi_k,
 * and Lagrange's equations are
 *   H phiddot + c + g G sin phi = Q,  c_i = sum_j C_ij sin(phi_i - phi_j) phidot_j^2,
 * C_ij = H_ij / cos(phi_i - phi_j), Q_1 = tau_1 + tau_2, Q_k = tau_{k+1} - tau_k
 * (tau_{n+1} = 0): the virtual work of the joint torques in phi.
 */
#ifndef RLARM_NLINK_H
#define RLARM_NLINK_H

#define NLINK_MAX 4        /* links at most */
#define NLINK_MAX_POINTS 8 /* point masses at most */

/* A point mass: m kg on link `link` (0-based) at distance s (m) from its proximal
 * joint along the link (negative: behind the joint, a counterweight). */
typedef struct {
    int link;
    double s;
    double m;
} nlink_point_t;

/* The arm: geometry, masses and torque limits. */
typedef struct {
    int n;                              /* links, 1..NLINK_MAX */
    double l[NLINK_MAX];                /* link lengths, m */
    double m[NLINK_MAX];                /* link masses, kg */
    double com[NLINK_MAX];              /* centre of mass from the proximal joint, m */
    double inertia[NLINK_MAX];          /* moment of inertia about the centre of mass, kg m^2 */
    double tau_max[NLINK_MAX];          /* |tau_k| saturation, Nm */
    int n_points;                       /* 0..NLINK_MAX_POINTS */
    nlink_point_t pt[NLINK_MAX_POINTS]; /* point masses */
    double g;                           /* gravity, m/s^2 */
} nlink_arm_t;

/* What the equations need, from nlink_prepare. */
typedef struct {
    int n;                          /* links */
    double l[NLINK_MAX];            /* link lengths, m */
    double gg[NLINK_MAX];           /* g G_k, N m */
    double c[NLINK_MAX][NLINK_MAX]; /* C_ij (kg m^2); C_kk = H_kk */
} nlink_dyn_t;

/* Joint state: angles (rad) and rates (rad/s); entries beyond n are unused. */
typedef struct {
    double th[NLINK_MAX];
    double thd[NLINK_MAX];
} nlink_state_t;

/* The paper's arm (Appendix A.3) as two links: link 1 uniform 1.6 kg, link 2
 * uniform 0.6 kg, m3 = 0.3 kg at link 2's tip, m4 = 0.5 kg at l3 = 0.05 m behind
 * the elbow; tau_max 20 Nm. Its dynamics are PAPER-NOTES' `rigid` model. */
void nlink_paper_arm(nlink_arm_t *a);

/* The three-link arm of issue 13: links 0.23, 0.15, 0.10 m (the paper's reach);
 * link 1 uniform 1.6 kg, links 2 and 3 uniform 0.36 and 0.24 kg (the paper's
 * link 2 of 0.6 kg over 0.25 m, cut by length); the paper's 0.5 kg elbow motor
 * (m4) at joint 2 and its 0.3 kg tip mass (m3) at the tip; torque limits 20, 5
 * and 1.5 Nm. */
void nlink_three_arm(nlink_arm_t *a);

/* 0 when a is usable (n in range, lengths > 0, masses and inertias >= 0, every
 * link with a positive second moment about its joint, points on existing links),
 * else -1. */
int nlink_check(const nlink_arm_t *a);

/* The coefficients of a (nlink_check'ed). */
void nlink_prepare(const nlink_arm_t *a, nlink_dyn_t *d);

/* Absolute link angles phi and rates phidot of state s. */
void nlink_abs(const nlink_dyn_t *d, const nlink_state_t *s, double phi[NLINK_MAX],
               double phid[NLINK_MAX]);

/* Joint positions p[1..n] (p[0] the shoulder, p[n] the tip), m, from the sines
 * and cosines of the absolute angles. */
void nlink_points_sc(const nlink_dyn_t *d, const double sphi[NLINK_MAX],
                     const double cphi[NLINK_MAX], double p[NLINK_MAX + 1][2]);

/* Joint positions of angles th (p[0] the shoulder, p[n] the tip), m. */
void nlink_fk(const nlink_dyn_t *d, const double th[NLINK_MAX], double p[NLINK_MAX + 1][2]);

/* K + V, J. */
double nlink_energy(const nlink_dyn_t *d, const nlink_state_t *s);

/* Joint accelerations (rad/s^2) at s under joint torques tau (Nm). */
void nlink_accel(const nlink_dyn_t *d, const nlink_state_t *s, const double tau[NLINK_MAX],
                 double acc[NLINK_MAX]);

/* One classical RK4 step of length h with constant torques. */
void nlink_rk4(const nlink_dyn_t *d, nlink_state_t *s, const double tau[NLINK_MAX], double h);

#endif /* RLARM_NLINK_H */
