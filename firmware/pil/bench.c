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
    float x[RLARM_STATE], tau[RLARM_JOINTS];
    *cmin = counter ? 0xFFFFFFFFu : 0u;
    *cmax = 0u;
    for (uint32_t s = 0; s < n; s++) {
#if RLARM_GOAL_INPUTS > 0
        /* a destination anywhere in the accepted box: every goal input's range */
        float d[2];
        for (int i = 0; i < 2; i++) {
            seed = seed * 1664525u + 1013904223u;
            d[i] = c->lim.dest_max * ((float)(seed >> 8) * (2.0f / 16777216.0f) - 1.0f);
        }
        (void)ctrl_set_dest(c, d);
#endif
        for (int i = 0; i < RLARM_STATE; i++) {
            seed = seed * 1664525u + 1013904223u;
            const float u = (float)(seed >> 8) * (1.0f / 16777216.0f);
            /* rates within +/-20 rad/s; angles 20 rad/s x one period inside the box,
             * so that the second reading of the pair stays in it */
            const float m = i % 2 ? 0.5f * (c->in_hi[i] - c->in_lo[i]) - 20.0f : 20.0f * SUPER_DT;
            x[i] = c->in_lo[i] + m + (c->in_hi[i] - c->in_lo[i] - 2.0f * m) * u;
        }
        /* the timed step is the second of a pair of readings that the sensor
         * supervisor accepts (a reading after ctrl_reset, then one a period later
         * on the same rates), so that the count includes all its checks */
        ctrl_reset(c);
        (void)ctrl_step(c, x, tau);
        for (int j = 0; j < RLARM_JOINTS; j++)
            x[2 * j] += x[2 * j + 1] * SUPER_DT;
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
