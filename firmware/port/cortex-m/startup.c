/*
 * startup.c - reset handler, the 16 system vectors and the fault path of the
 * Cortex-M ports (mps2-an386, stm32f405, and the bench images of make bench-fw on
 * Cortex-M4F, M7 and M0). A port adds its external interrupt
 * vectors in the section ".vectors.irq", which sections.ld places right after
 * these 16 words.
 *
 * Reset: enable the FPU (CPACR: full access to CP10 and CP11) before any float
 * instruction, copy .data from its load address in flash, zero .bss, run main,
 * then report main's status to the debugger (semihosting SYS_EXIT) and stop.
 * Every fault vector calls board_safe_state(BOARD_SAFE_EXCEPTION, vector): the
 * weak default below ends a qemu run with a non-zero status instead of hanging.
 */
#include <stdint.h>

#include "board.h"
#include "semihost.h"

extern uint32_t __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];

int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

#define CPACR (*(volatile uint32_t *)0xE000ED88u) /* Coprocessor Access Control */

void Reset_Handler(void)
{
#if defined(__ARM_FP)
    /* (a soft-float build, as the Cortex-M0 benchmark's, has no FPU to enable) */
    CPACR |= 0xFu << 20; /* CP10, CP11 full access */
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    const uint32_t *src = __data_load;
    for (uint32_t *d = __data_start; d < __data_end;)
        *d++ = *src++;
    for (uint32_t *b = __bss_start; b < __bss_end;)
        *b++ = 0u;
    board_exit(main());
}

void Fault_Handler(void)
{
    uint32_t ipsr;
    __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
    board_safe_state(BOARD_SAFE_EXCEPTION, ipsr & 0x1FFu);
}

/* The default safe state: mask interrupts and end the run (qemu: exit status 1).
 * On hardware without a debugger the semihosting BKPT locks the core up, with the
 * motor outputs left as they were: a real application overrides this. */
__attribute__((weak)) void board_safe_state(uint32_t cause, uint32_t detail)
{
    (void)cause;
    (void)detail;
    __asm volatile("cpsid i" ::: "memory");
    semihost_exit(99);
}

/* The Cortex-M4 system vectors: initial SP, reset, 14 system exceptions. */
typedef void (*vector_t)(void);
__attribute__((section(".vectors"), used)) static const vector_t vectors[16] = {
    (vector_t)(uintptr_t)__stack_top, /* initial main stack pointer */
    Reset_Handler,                    /* reset */
    Fault_Handler,                    /* NMI */
    Fault_Handler,                    /* HardFault */
    Fault_Handler,                    /* MemManage */
    Fault_Handler,                    /* BusFault */
    Fault_Handler,                    /* UsageFault */
    0, 0, 0, 0,                       /* reserved */
    Fault_Handler,                    /* SVCall */
    Fault_Handler,                    /* DebugMonitor */
    0,                                /* reserved */
    Fault_Handler,                    /* PendSV */
    Fault_Handler,                    /* SysTick */
};
