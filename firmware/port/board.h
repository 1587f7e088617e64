/*
 * board.h - what every port (firmware/port/<target>/) gives the firmware
 * application, here the processor-in-the-loop server firmware/pil/pil.c, and the
 * one hook the application gives the port back.
 *
 * Ports: mps2-an386 (Cortex-M4F, qemu -M mps2-an386), stm32f405 (Cortex-M4F, qemu
 * -M netduinoplus2 and a real STM32F405 board), riscv-virt (RV32IMAFC, qemu -M
 * virt). All are polled-UART, single-core, no C library in the control path.
 */
#ifndef RLARM_BOARD_H
#define RLARM_BOARD_H

#include <stdint.h>

#include "rlarm_config.h"
#include "rlarm_ctrl.h"

/* The port's name: "mps2-an386", "stm32f405" or "riscv-virt". */
extern const char board_name[];

/* Clocks, the serial link and the cycle counter; called first in main. */
void board_init(void);

/* Start the control loop on c (ctrl_init has accepted its tables). Ports without
 * a timer loop (mps2-an386, riscv-virt) only remember c. */
void board_start(ctrl_instance_t *c);

/* One control step on the sensed state x, as the port's control loop runs it:
 * mps2-an386 and riscv-virt call ctrl_step at once (the host paces the loop);
 * stm32f405 hands x to its timer interrupt, which runs ctrl_step at the next tick,
 * and waits for that tick's torques. Returns the step's CTRL_FAULT_* flags. */
uint32_t board_step(ctrl_instance_t *c, const float x[RLARM_STATE], float tau[RLARM_JOINTS]);

/* The serial link (polled): send one byte; wait for one byte. */
void board_putc(char c);
char board_getc(void);

/* A free-running counter read around each benchmarked step: DWT CYCCNT cycles
 * on Cortex-M (qemu does not model the DWT: it reads 0 there), minstret retired
 * instructions on RISC-V. */
uint32_t board_counter(void);

/* Leave the program: under qemu, end the emulator with status 0 (status == 0)
 * or non-zero. Never returns. */
void board_exit(int status) __attribute__((noreturn));

/* Causes of board_safe_state. */
#define BOARD_SAFE_EXCEPTION 1u /* CPU fault (HardFault, MemManage, BusFault, UsageFault,
                                   NMI; RISC-V: any trap); detail = the vector or mcause */
#define BOARD_SAFE_INIT 2u      /* ctrl_init refused the tables; detail = its CTRL_E_* code
                                   (CTRL_E_CRC: corrupted flash) */
#define BOARD_SAFE_OVERRUN 3u   /* stm32f405: a tick came while the previous step ran;
                                   detail = the tick number */

/* The application's safe state: brakes on, motor drivers disabled. Called with
 * interrupts masked, never returns to the caller's work. Every port defines a weak
 * default that ends the program with a non-zero status (qemu exits; on hardware
 * it halts in a loop, leaving the motor outputs as they were, which is NOT safe:
 * a real application must define this function). Zero torque is not a safe
 * state for an arm under gravity. */
void board_safe_state(uint32_t cause, uint32_t detail) __attribute__((noreturn));

#endif /* RLARM_BOARD_H */
