/*
 * startup.c - vector table and reset handler of the MPS2 AN386 port (Cortex-M4F).
 *
 * Reset: enable the FPU (CPACR: full access to CP10 and CP11) before any float
 * instruction, copy .data from its load address in flash, zero .bss, run main,
 * then report main's status to the debugger (semihosting SYS_EXIT) and stop.
 * Every fault handler reports failure the same way, so that a crashed firmware
 * ends the qemu run with a non-zero status instead of hanging the test.
 */
#include <stdint.h>

#include "semihost.h"

extern uint32_t __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];

int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

#define CPACR (*(volatile uint32_t *)0xE000ED88u)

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
    semihost_exit(main());
}

void Fault_Handler(void)
{
    semihost_exit(99);
}

/* The Cortex-M4 vector table: initial SP, reset, 14 system exceptions; this port
 * uses no interrupt, so the external ones are left out. */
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
