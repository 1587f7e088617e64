/*
 * control_loop.h - the STM32F405 control loop: TIM2's update interrupt every
 * period_us microseconds runs one ctrl_step, the DWT cycle counter read around
 * it. Reusable on a real board: the application provides the two functions
 * below (the PIL image's are in board.c) and board_safe_state (board.h).
 *
 * Each tick, in the interrupt (priority CONTROL_LOOP_PRIO):
 *   1. loop_sense(x): the state now (a real board reads its encoders here); 0
 *      when there is none, and the tick only counts as idle;
 *   2. flags = ctrl_step(c, x, tau), cycles = DWT CYCCNT after - before;
 *   3. loop_actuate(tau, flags): torques to the motor drivers; flags != 0 means
 *      tau = 0 for a sensor or table fault, and the application decides (for
 *      example brakes after N faulted steps);
 *   4. if the next tick is already pending, the step overran its period:
 *      board_safe_state(BOARD_SAFE_OVERRUN, tick).
 */
#ifndef RLARM_STM32_CONTROL_LOOP_H
#define RLARM_STM32_CONTROL_LOOP_H

#include <stdint.h>

#include "rlarm_config.h"
#include "rlarm_ctrl.h"

#define CONTROL_LOOP_PRIO 0x40u /* NVIC priority byte of TIM2 (0 = highest) */

/* What the loop has done; read in thread mode. */
typedef struct {
    volatile uint32_t ticks;      /* timer updates seen */
    volatile uint32_t idle;       /* ticks without a state (loop_sense gave 0) */
    volatile uint32_t steps;      /* ctrl_step calls */
    volatile uint32_t cycles;     /* DWT cycles of the latest step */
    volatile uint32_t cycles_max; /* the most of any step */
} control_loop_stats_t;

extern control_loop_stats_t control_loop_stats;

/* Provided by the application: see the top of this file. */
int loop_sense(float x[RLARM_STATE]);
void loop_actuate(const float tau[RLARM_JOINTS], uint32_t flags);

/* Start TIM2 at one update every period_us (1..2^32 us) on controller c. */
void control_loop_start(ctrl_instance_t *c, uint32_t period_us);

#endif /* RLARM_STM32_CONTROL_LOOP_H */
