/*
 * rlarm_prng.h - seedable PCG32 generator (O'Neill 2014, pcg32_random_r) and a
 * Gaussian sampler, identical on every target.
 *
 * The integer stream is the reference PCG32 (XSH-RR, 64-bit LCG): seeding with
 * (42, 54) gives 0xa15c02b7, 0x7b47f409, 0xba1d3330, ... as pcg32-demo does.
 * The Gaussian is Marsaglia's polar method on 24-bit uniforms with our own
 * logarithm (prng_logf), sqrtf (correctly rounded by IEEE 754) and no libm
 * transcendental, so it is bit-identical wherever float arithmetic is IEEE single
 * precision without fused multiply-add (we build with -ffp-contract=off).
 */
#ifndef RLARM_PRNG_H
#define RLARM_PRNG_H

#include <stdint.h>

/* Generator state; copy it to checkpoint, assign it to restore. */
typedef struct {
    uint64_t state;   /* LCG state */
    uint64_t inc;     /* stream increment, always odd */
    float spare;      /* second polar-method deviate, valid when has_spare */
    uint32_t has_spare; /* 1 when spare holds an unused deviate */
} prng_t;

/* Seed as pcg32_srandom_r(seed, stream). */
void prng_seed(prng_t *g, uint64_t seed, uint64_t stream);

/* Next 32 uniform bits. */
uint32_t prng_u32(prng_t *g);

/* Uniform float in [0, 1), 24 random bits. */
float prng_uniform(prng_t *g);

/* Standard normal deviate N(0, 1). */
float prng_gauss(prng_t *g);

/* Natural logarithm of x > 0 (finite, normal or subnormal), within 2 ulp of logf;
 * used by prng_gauss so that no libm result enters the stream. */
float prng_logf(float x);

#endif /* RLARM_PRNG_H */
