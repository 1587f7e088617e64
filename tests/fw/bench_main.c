/*
 * bench_main.c - the instruction-count image of `make bench-fw`: the controller
 * with the compiled-in tables (rlarm_tables_gen.h) and nothing else of a board but
 * the vectors and semihosting, so the same image runs on every qemu machine of the
 * benchmark (Cortex-M4F AN386, Cortex-M7 AN500, Cortex-M0 micro:bit).
 *
 * At boot: BENCH_STEPS greedy steps of bench_run (firmware/pil/bench.h, the loop
 * of the PIL server's B command), each call bracketed by bench_begin / bench_end,
 * whose addresses tools/fw_report.py finds in the execution trace; exit status 0,
 * or 1 when ctrl_init refuses the tables, 2 when a step faulted.
 */
#include <stdint.h>

#include "bench.h"
#include "rlarm_config.h"
#include "rlarm_ctrl.h"
#include "rlarm_tables_gen.h"
#include "semihost.h"

#ifndef BENCH_STEPS
#define BENCH_STEPS 200u
#endif

int main(void);

static ctrl_instance_t ctrl;

int main(void)
{
    ctrl_limits_t lim;
    uint32_t cmin, cmax;
    ctrl_limits_default(&lim);
    if (ctrl_init(&ctrl, &rlarm_tables, &lim) != CTRL_OK) {
        semihost_write0("bench: ctrl_init refused the tables\n");
        return 1;
    }
    /* no counter: the trace counts the instructions */
    return bench_run(&ctrl, BENCH_STEPS, NULL, &cmin, &cmax) != 0u ? 2 : 0;
}
