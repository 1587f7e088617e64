/*
 * trig.h - sin and cos of one double together, the same bits on every machine.
 *
 * Why not libm: glibc picks its sin/cos variant at run time (FMA or not), so
 * two machines could integrate the same trial into different last bits and train
 * different tables from the same seed. These are fdlibm's kernel polynomials
 * (__kernel_sin, __kernel_cos on [-pi/4, pi/4]) after a two-part Cody-Waite
 * reduction by pi/2, in plain double arithmetic (built with -ffp-contract=off).
 * The polynomials are evaluated with split (Estrin) steps, for a shorter chain of
 * dependent operations than Horner's, and without fdlibm's tail of the reduced
 * argument: the error stays within about 2 ulp (tests/check_arm.c checks it against
 * libm). The reduction is exact enough for |x| < 1e5 rad (the arm's angles stay
 * within a few turns); beyond it, and for NaN and infinities, libm answers.
 */
#ifndef RLARM_TRIG_H
#define RLARM_TRIG_H

#include <math.h>

/* sin and cos of y, |y| <= pi/4: fdlibm's kernel polynomials, split for a short
 * dependency chain (the RK4 stages of the simulator wait on them). */
static inline void trig_kernel(double y, double *s, double *c)
{
    static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    const double z = y * y, zz = z * z, v = z * y;
    /* sin y = y + y^3 (S1 + z (S2 + S3 z + ... + S6 z^4)) */
    const double ps = (S2 + z * S3) + zz * ((S4 + z * S5) + zz * S6);
    *s = y + v * (S1 + z * ps);
    /* cos y = 1 - z/2 + z r, r = C1 z + ... + C6 z^6; 1 - z/2 as fdlibm keeps it exact */
    const double rc = z * ((C1 + z * C2) + zz * C3) + (zz * zz) * ((C4 + z * C5) + zz * C6);
    const double hz = 0.5 * z, w1 = 1.0 - hz;
    *c = w1 + (((1.0 - w1) - hz) + z * rc);
}

static inline void trig_sincos(double x, double *s, double *c)
{
    static const double invpio2 = 6.36619772367581382433e-01;
    static const double pio2_1 = 1.57079632673412561417e+00;  /* first 33 bits of pi/2 */
    static const double pio2_1t = 6.07710050650619224932e-11; /* pi/2 - pio2_1 */
    if (!(fabs(x) < 1e5)) {
        *s = sin(x);
        *c = cos(x);
        return;
    }
    /* n = nearest integer to x / (pi/2), by the 1.5 * 2^52 rounding trick */
    const double fn = (x * invpio2 + 0x1.8p52) - 0x1.8p52;
    const int n = (int)fn;
    const double y = (x - fn * pio2_1) - fn * pio2_1t; /* reduced argument */
    double ks, kc;
    trig_kernel(y, &ks, &kc);
    /* a switch, not a select by tables: the quadrant of a joint seldom changes from
     * one call to the next, so the branch predicts well and costs less (measured) */
    switch (n & 3) {
    case 0:
        *s = ks;
        *c = kc;
        break;
    case 1:
        *s = kc;
        *c = -ks;
        break;
    case 2:
        *s = -ks;
        *c = -kc;
        break;
    default:
        *s = -kc;
        *c = ks;
        break;
    }
}

#endif /* RLARM_TRIG_H */
