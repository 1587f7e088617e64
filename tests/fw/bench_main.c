/*
 * bench_main.c - the instruction-count image of `make bench-fw`: the controller
 * with the compiled-in tables (rlarm_tables_gen.h) and nothing else of a board but
 * the vectors and semihosting, so the same image runs on every qemu machine of the
 * benchmark (Cortex-M4F AN386, Cortex-M7 AN500, Cortex-M0 micro:bit).
 *
 * At boot: BENCH_STEPS greedy steps at states spread over the accepted box (a
 * 32-bit LCG), each call bracketed by bench_begin / bench_end, whose addresses
 * tools/fw_report.py finds in the execution trace; exit status 0, or 1 when
 * ctrl_init refuses the tables, 2 when a step faulted.
 */
#include <stdint.h>

#include "rlarm_config.h"
#include "rlarm_ctrl.h"
#include "rlarm_tables_gen.h"
#include "semihost.h"

#ifndef BENCH_STEPS
#define BENCH_STEPS 200u
#endif

int main(void);
void bench_begin(void) __attribute__((noinline));
void bench_end(void) __attribute__((noinline));
uint32_t bench(uint32_t n) __attribute__((noinline));

static ctrl_instance_t ctrl;

/* Markers: noinline so that they exist, the asm so that they are not merged. */
void bench_begin(void)
{
    __asm volatile("" ::: "memory");
}
void bench_end(void)
{
    __asm volatile("" ::: "memory");
}

/* n steps; the trace between the markers is ctrl_step and what it calls, plus
 * this function's own glue, which fw_report leaves out. */
uint32_t bench(uint32_t n)
{
    uint32_t seed = 12345u, faults = 0;
    float x[RLARM_INPUTS], tau[RLARM_JOINTS];
    for (uint32_t s = 0; s < n; s++) {
        for (int i = 0; i < RLARM_INPUTS; i++) {
            seed = seed * 1664525u + 1013904223u;
            const float u = (float)(seed >> 8) * (1.0f / 16777216.0f);
            x[i] = ctrl.in_lo[i] + (ctrl.in_hi[i] - ctrl.in_lo[i]) * u;
        }
        bench_begin();
        faults += ctrl_step(&ctrl, x, tau) != 0u;
        bench_end();
    }
    return faults;
}

int main(void)
{
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    if (ctrl_init(&ctrl, &rlarm_tables, &lim) != CTRL_OK) {
        semihost_write0("bench: ctrl_init refused the tables\n");
        return 1;
    }
    return bench(BENCH_STEPS) != 0u ? 2 : 0;
}
