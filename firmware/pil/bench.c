/* bench.c - the benchmark loop (see bench.h). */
#include "bench.h"

/* noinline so that they exist, the asm so that they are not merged */
void bench_begin(void)
{
    __asm volatile("" ::: "memory");
}
void bench_end(void)
{
    __asm volatile("" ::: "memory");
}

uint32_t bench_run(ctrl_instance_t *c, uint32_t n, uint32_t (*counter)(void), uint32_t *cmin,
                   uint32_t *cmax)
{
    uint32_t seed = 12345u, faults = 0;
    float x[RLARM_INPUTS], tau[RLARM_JOINTS];
    *cmin = counter ? 0xFFFFFFFFu : 0u;
    *cmax = 0u;
    for (uint32_t s = 0; s < n; s++) {
        for (int i = 0; i < RLARM_INPUTS; i++) {
            seed = seed * 1664525u + 1013904223u;
            const float u = (float)(seed >> 8) * (1.0f / 16777216.0f);
            x[i] = c->in_lo[i] + (c->in_hi[i] - c->in_lo[i]) * u;
        }
        const uint32_t c0 = counter ? counter() : 0u;
        bench_begin();
        faults += ctrl_step(c, x, tau) != 0u;
        bench_end();
        if (counter) {
            const uint32_t dc = counter() - c0;
            *cmin = dc < *cmin ? dc : *cmin;
            *cmax = dc > *cmax ? dc : *cmax;
        }
    }
    return faults;
}
