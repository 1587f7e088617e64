/* prng.c - PCG32 and a libm-free Gaussian (see rlarm_prng.h). */
#include "rlarm_prng.h"

#include <math.h>

/* The square root, correctly rounded by IEEE 754 everywhere. GCC's builtin, because
 * the firmware is built -ffreestanding (no builtins implied): with the firmware's
 * -fno-math-errno it is the FPU's one instruction, never libm's sqrtf, which would
 * link newlib's __errno and impure_data into the image. */
#if defined(__GNUC__)
#define SQRTF(x) __builtin_sqrtf(x)
#else
#define SQRTF(x) sqrtf(x)
#endif

#define PCG_MULT 6364136223846793005ull

void prng_seed(prng_t *g, uint64_t seed, uint64_t stream)
{
    /* pcg32_srandom_r */
    g->state = 0u;
    g->inc = (stream << 1u) | 1u;
    (void)prng_u32(g);
    g->state += seed;
    (void)prng_u32(g);
    g->spare = 0.0f;
    g->has_spare = 0u;
}

uint32_t prng_u32(prng_t *g)
{
    const uint64_t old = g->state;
    g->state = old * PCG_MULT + g->inc;
    const uint32_t xorshifted = (uint32_t)(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = (uint32_t)(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

float prng_uniform(prng_t *g)
{
    /* 24 bits: exactly representable, so the result is < 1. */
    return (float)(prng_u32(g) >> 8) * (1.0f / 16777216.0f);
}

/* Bits of a float and back, by the union C99 allows for type punning. */
typedef union {
    float f;
    uint32_t u;
} fbits_t;

float prng_logf(float x)
{
    fbits_t b;
    b.f = x;
    int32_t e = 0;
    if ((b.u >> 23) == 0u) { /* subnormal: scale into the normal range first */
        b.f = x * 8388608.0f; /* 2^23 */
        e = -23;
    }
    /* x = m * 2^e with m in [sqrt(1/2), sqrt(2)) */
    e += (int32_t)((b.u >> 23) & 0xffu) - 127;
    b.u = (b.u & 0x007fffffu) | 0x3f800000u;
    if (b.f > 1.41421356f) {
        b.f *= 0.5f;
        e += 1;
    }
    /* ln m = 2 atanh(t), t = (m - 1)/(m + 1), |t| < 0.1716: the odd series to t^9
     * leaves an error below 1e-9, far under float's half ulp. */
    const float t = (b.f - 1.0f) / (b.f + 1.0f);
    const float t2 = t * t;
    const float s = t * (2.0f + t2 * (0.666666667f + t2 * (0.4f + t2 * (0.285714286f +
                                                                      t2 * 0.222222222f))));
    return (float)e * 0.693147181f + s;
}

float prng_gauss(prng_t *g)
{
    if (g->has_spare) {
        g->has_spare = 0u;
        return g->spare;
    }
    /* Marsaglia's polar method: accepts pi/4 of the pairs. */
    float u, v, s;
    do {
        u = 2.0f * prng_uniform(g) - 1.0f;
        v = 2.0f * prng_uniform(g) - 1.0f;
        s = u * u + v * v;
    } while (s >= 1.0f || s == 0.0f);
    const float m = SQRTF(-2.0f * prng_logf(s) / s);
    g->spare = v * m;
    g->has_spare = 1u;
    return u * m;
}
