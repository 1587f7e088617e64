/* cortex_m.c - what both Cortex-M4F ports share behind board.h: the DWT cycle
 * counter, the semihosting exit. */
#include <stdint.h>

#include "board.h"
#include "cortex_m.h"
#include "semihost.h"

void cm_counter_init(void)
{
    CM_DEMCR |= CM_DEMCR_TRCENA; /* power the DWT */
    CM_DWT_CYCCNT = 0u;
    CM_DWT_CTRL |= CM_DWT_CTRL_CYCCNTENA;
}

uint32_t board_counter(void)
{
    return CM_DWT_CYCCNT;
}

void board_exit(int status)
{
    semihost_exit(status);
}
