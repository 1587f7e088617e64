/* uart.c - polled CMSDK APB UART0 (MPS2 AN386: 0x40004000, 25 MHz APB clock). */
#include "uart.h"

#include <stdint.h>

#define UART0_BASE 0x40004000u
#define UART_DATA (*(volatile uint32_t *)(UART0_BASE + 0x00u))
#define UART_STATE (*(volatile uint32_t *)(UART0_BASE + 0x04u)) /* bit 0 TX full, bit 1 RX full */
#define UART_CTRL (*(volatile uint32_t *)(UART0_BASE + 0x08u))  /* bit 0 TX enable, bit 1 RX enable */
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0_BASE + 0x10u))

#define STATE_TXFULL 0x1u
#define STATE_RXFULL 0x2u

void uart_init(void)
{
    UART_BAUDDIV = 25000000u / 115200u; /* 217: 115200 baud from 25 MHz */
    UART_CTRL = 0x3u;
}

void uart_putc(char c)
{
    while (UART_STATE & STATE_TXFULL)
        ;
    UART_DATA = (uint32_t)(unsigned char)c;
}

void uart_puts(const char *s)
{
    while (*s)
        uart_putc(*s++);
}

char uart_getc(void)
{
    while (!(UART_STATE & STATE_RXFULL))
        ;
    return (char)(UART_DATA & 0xFFu);
}
