/*
 * board.c - the RISC-V port behind board.h, for qemu -M virt (hw/riscv/virt.c):
 * the NS16550A UART at 0x10000000 (qemu's -serial 0) polled, the SiFive test
 * device at 0x100000 to end the run, minstret as the step counter. The host
 * paces the loop: every step runs at once. No C library at all: memcpy and
 * memset, which GCC may emit for struct copies, are here.
 */
#include <stddef.h>
#include <stdint.h>

#include "board.h"

#define UART_BASE 0x10000000u
#define UART_RBR (*(volatile uint8_t *)(UART_BASE + 0u)) /* receive buffer (read) */
#define UART_THR (*(volatile uint8_t *)(UART_BASE + 0u)) /* transmit holding (write) */
#define UART_FCR (*(volatile uint8_t *)(UART_BASE + 2u)) /* FIFO control */
#define UART_LCR (*(volatile uint8_t *)(UART_BASE + 3u)) /* line control */
#define UART_LSR (*(volatile uint8_t *)(UART_BASE + 5u)) /* line status */
#define LSR_DR 0x01u   /* data ready */
#define LSR_THRE 0x20u /* transmit holding register empty */

/* SiFive test finisher: 0x5555 passes; (code << 16) | 0x3333 fails with code. */
#define TEST_DEV (*(volatile uint32_t *)0x00100000u)
#define TEST_PASS 0x5555u
#define TEST_FAIL 0x3333u

void *memcpy(void *dst, const void *src, size_t n);
void *memset(void *dst, int c, size_t n);
void rv_trap(uint32_t mcause, uint32_t mepc) __attribute__((noreturn));

void *memcpy(void *dst, const void *src, size_t n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    while (n--)
        *d++ = *s++;
    return dst;
}

void *memset(void *dst, int c, size_t n)
{
    unsigned char *d = dst;
    while (n--)
        *d++ = (unsigned char)c;
    return dst;
}

const char board_name[] = "riscv-virt";

void board_init(void)
{
    UART_LCR = 0x03u; /* 8N1 (the divisor matters on hardware only) */
    UART_FCR = 0x01u; /* FIFOs on */
}

void board_start(ctrl_instance_t *c)
{
    (void)c;
}

uint32_t board_step(ctrl_instance_t *c, const float x[RLARM_STATE], float tau[RLARM_JOINTS])
{
    return ctrl_step(c, x, tau);
}

void board_putc(char c)
{
    while (!(UART_LSR & LSR_THRE))
        ;
    UART_THR = (uint8_t)c;
}

char board_getc(void)
{
    while (!(UART_LSR & LSR_DR))
        ;
    return (char)UART_RBR;
}

uint32_t board_counter(void)
{
    uint32_t n;
    __asm volatile("csrr %0, minstret" : "=r"(n));
    return n;
}

void board_exit(int status)
{
    TEST_DEV = status == 0 ? TEST_PASS : ((uint32_t)(status & 0xFFFF) << 16) | TEST_FAIL;
    for (;;)
        __asm volatile("wfi");
}

void rv_trap(uint32_t mcause, uint32_t mepc)
{
    (void)mepc;
    board_safe_state(BOARD_SAFE_EXCEPTION, mcause);
}

/* The default safe state: end the run with status 99 (see board.h). */
__attribute__((weak)) void board_safe_state(uint32_t cause, uint32_t detail)
{
    (void)cause;
    (void)detail;
    board_exit(99);
}
