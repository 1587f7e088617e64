/* board.c - the MPS2 AN386 port behind board.h: polled CMSDK APB UART0
 * (0x40004000, 25 MHz APB clock), and a control loop paced by the host: every
 * step runs at once, in thread mode. */
#include <stdint.h>

#include "board.h"
#include "cortex_m.h"

#define UART0_BASE 0x40004000u
#define UART_DATA CM_REG(UART0_BASE + 0x00u)
#define UART_STATE CM_REG(UART0_BASE + 0x04u) /* bit 0 TX full, bit 1 RX full */
#define UART_CTRL CM_REG(UART0_BASE + 0x08u)  /* bit 0 TX enable, bit 1 RX enable */
#define UART_BAUDDIV CM_REG(UART0_BASE + 0x10u)

#define STATE_TXFULL 0x1u
#define STATE_RXFULL 0x2u

const char board_name[] = "mps2-an386";

void board_init(void)
{
    UART_BAUDDIV = 25000000u / 115200u; /* 217: 115200 baud from 25 MHz (hardware only) */
    UART_CTRL = 0x3u;
    cm_counter_init();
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
    while (UART_STATE & STATE_TXFULL)
        ;
    UART_DATA = (uint32_t)(unsigned char)c;
}

char board_getc(void)
{
    while (!(UART_STATE & STATE_RXFULL))
        ;
    return (char)(UART_DATA & 0xFFu);
}
