/* goal.c - the destination as CMAC input; see rlarm_goal.h. */
#include "rlarm_goal.h"

int goal_geom_check(const goal_geom_t *g)
{
    if (g->enc != GOAL_ENC_ERROR && g->enc != GOAL_ENC_ABS)
        return GOAL_E_ENC;
    for (int k = 0; k < RLARM_JOINTS; k++)
        if (!(g->link[k] > 0.0f && g->link[k] <= 3.4e38f))
            return GOAL_E_LINK;
    return GOAL_OK;
}

void goal_sincosf(float x, float *s, float *c)
{
    /* pi/2 in two parts: the first with 12 significant bits, so n * PIO2_HI is exact
     * for |n| < 2^12 (|x| < 1e4 rad gives |n| <= 6367) */
    static const float TWO_OVER_PI = 0.636619772f;
    static const float PIO2_HI = 1.5703125f;
    static const float PIO2_LO = 4.83826794897e-4f;
    if (!(x > -1e4f && x < 1e4f)) {
        *s = *c = (x - x) / (x - x); /* NaN, raised without libm */
        return;
    }
    /* the nearest integer to x / (pi/2); |x| < 1e4 keeps the conversion defined. The
     * half takes t's sign bit (-0 gives -0.5: n = 0 all the same), and the quadrant
     * below is chosen with integer masks: no branch on x, so that the control step
     * takes the same instructions for every accepted reading. */
    const float t = x * TWO_OVER_PI;
    const int n = (int)(t + rlarm_u2f(0x3f000000u | (rlarm_f2u(t) & 0x80000000u)));
    const float fn = (float)n;
    const float y = (x - fn * PIO2_HI) - fn * PIO2_LO; /* |y| <= pi/4 + rounding */
    const float z = y * y;
    /* Cephes sinf and cosf kernels on [-pi/4, pi/4] */
    const float ks = y + y * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
    const float kc = 1.0f - 0.5f * z +
                     z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
    /* quadrant q = n mod 4: (sin, cos) = (ks, kc), (kc, -ks), (-ks, -kc), (-kc, ks):
     * swapped when q is odd, sin negated when q & 2, cos when (q + 1) & 2 (negation
     * is the sign bit) */
    const uint32_t q = (uint32_t)n, swap = 0u - (q & 1u);
    const uint32_t bs = rlarm_f2u(ks), bc = rlarm_f2u(kc);
    *s = rlarm_u2f(((bs & ~swap) | (bc & swap)) ^ (q & 2u) << 30);
    *c = rlarm_u2f(((bc & ~swap) | (bs & swap)) ^ ((q + 1u) & 2u) << 30);
}

void goal_tip(const goal_geom_t *g, const float th[RLARM_JOINTS], float tip[2])
{
    float phi = 0.0f, x = 0.0f, y = 0.0f;
    for (int k = 0; k < RLARM_JOINTS; k++) {
        float s, c;
        phi = k == 0 ? th[0] : phi - th[k]; /* phi_k = phi_{k-1} - theta_k */
        goal_sincosf(phi, &s, &c);
        x += g->link[k] * s;
        y -= g->link[k] * c;
    }
    tip[0] = x;
    tip[1] = y;
}

#if RLARM_GOAL_INPUTS > 0
void goal_inputs(const goal_geom_t *g, const float dest[2], float x[RLARM_INPUTS])
{
    if (g->enc == GOAL_ENC_ABS) {
        x[RLARM_STATE] = dest[0];
        x[RLARM_STATE + 1] = dest[1];
        return;
    }
    float th[RLARM_JOINTS], tip[2];
    for (int k = 0; k < RLARM_JOINTS; k++)
        th[k] = x[2 * k];
    goal_tip(g, th, tip);
    x[RLARM_STATE] = dest[0] - tip[0];
    x[RLARM_STATE + 1] = dest[1] - tip[1];
}
#endif
