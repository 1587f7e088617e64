/*
 * bench.h - the benchmark loop shared by the PIL server's "B n" command
 * (firmware/pil/pil.c: the port's counter around each step, minstret on RISC-V,
 * DWT CYCCNT cycles on a Cortex-M part) and the bench image of `make bench-fw`
 * (tests/fw/bench_main.c: the instructions of each step counted in qemu's trace).
 */
#ifndef RLARM_BENCH_H
#define RLARM_BENCH_H

#include <stdint.h>

#include "rlarm_config.h"
#include "rlarm_ctrl.h"

/* Markers around each ctrl_step call: tools/fw_report.py finds their addresses
 * in the execution trace. */
void bench_begin(void) __attribute__((noinline));
void bench_end(void) __attribute__((noinline));

/* n greedy steps of c (ctrl_init has accepted its tables) at states spread over
 * its accepted box (a 32-bit LCG), rates within +/-20 rad/s, each the second of a
 * pair of readings the sensor supervisor accepts (ctrl_reset before each pair),
 * each timed call between bench_begin and bench_end;
 * with a counter, it is read before bench_begin and after bench_end, and
 * *cmin, *cmax get the least and the most difference (0 and 0 without one).
 * Returns the number of faulted steps. */
uint32_t bench_run(ctrl_instance_t *c, uint32_t n, uint32_t (*counter)(void), uint32_t *cmin,
                   uint32_t *cmax) __attribute__((noinline));

#endif /* RLARM_BENCH_H */
