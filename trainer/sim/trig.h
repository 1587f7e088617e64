/*
 * trig.h - sin and cos of one double together, the same bits on every machine.
 *
 * Why not libm: glibc picks its sin/cos variant at run time (FMA or not), so
 * two machines could integrate the same trial into different last bits and train
 * different tables from the same seed. These are fdlibm's kernels (__kernel_sin,
 * __kernel_cos: error below 1 ulp on [-pi/4, pi/4]) after a two-part Cody-Waite
 * reduction by pi/2, in plain double arithmetic (built with -ffp-contract=off),
 * about 1.5 times faster than glibc's sincos here. The reduction is exact enough
 * for |x| < 1e5 rad (the arm's angles stay within a few turns); beyond it, and for
 * NaN and infinities, libm answers.
 */
#ifndef RLARM_TRIG_H
#define RLARM_TRIG_H

#include <math.h>

/* fdlibm's __kernel_sin and __kernel_cos together: sin and cos of y0 + y1 for
 * |y0 + y1| <= pi/4, y1 the tail of y0 (0 for a plain argument). */
static inline void trig_kernel(double y0, double y1, double *s, double *c)
{
    static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    const double z = y0 * y0, v = z * y0;
    const double rs = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    *s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * S1);
    const double zz = z * z;
    const double rc = z * (C1 + z * (C2 + z * C3)) + zz * zz * (C4 + z * (C5 + z * C6));
    const double hz = 0.5 * z, w1 = 1.0 - hz;
    *c = w1 + (((1.0 - w1) - hz) + (z * rc - y0 * y1));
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
    const double r = x - fn * pio2_1, w = fn * pio2_1t;
    const double y0 = r - w, y1 = (r - y0) - w; /* reduced argument y0 + y1 */
    double ks, kc;
    trig_kernel(y0, y1, &ks, &kc);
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
