/*
 * clock.c - the clock setup a real STM32F405 needs for 168 MHz (RM0090 6.3):
 *   1. PWR: regulator scale 1 (VOS), needed above 144 MHz;
 *   2. HSE on, wait for HSERDY;
 *   3. PLL from HSE: M = HSE / 2 MHz (VCO input 2 MHz, the manual's advice
 *      against jitter), N = 168 (VCO 336 MHz), P = 2 (168 MHz), Q = 7 (48 MHz
 *      for USB/SDIO); PLL on, wait for PLLRDY;
 *   4. flash: 5 wait states, prefetch, instruction and data caches (the ART
 *      accelerator) BEFORE the faster clock is selected;
 *   5. AHB /1, APB1 /4 (42 MHz), APB2 /2 (84 MHz), then SYSCLK = PLL, wait until
 *      SWS reports it.
 * Every wait is bounded. Under qemu (-DSTM32F405_QEMU=1) the writes go to an
 * unimplemented device and no ready bit ever rises, so the waits are skipped.
 */
#include "clock.h"

#include "rlarm_config.h"
#include "stm32f405.h"

#define PLL_M (STM32F405_HSE_HZ / 2000000u)
#define PLL_N 168u
#define PLL_Q 7u
#define WAIT_LOOPS 1000000u /* > 10 ms at the 16 MHz HSI: HSE start-up is 2 ms typical */

RLARM_STATIC_ASSERT(STM32F405_HSE_HZ % 2000000u == 0u && PLL_M >= 2u && PLL_M <= 63u,
                    hse_is_4_to_126_mhz_in_steps_of_2);

#if defined(STM32F405_QEMU) && STM32F405_QEMU
#define QEMU_NO_RCC 1
#else
#define QEMU_NO_RCC 0
#endif

/* Wait until (reg & mask) == want; 0, or -1 after WAIT_LOOPS reads. */
static int wait_for(volatile uint32_t *reg, uint32_t mask, uint32_t want)
{
    if (QEMU_NO_RCC)
        return 0;
    for (uint32_t n = 0; n < WAIT_LOOPS; n++)
        if ((*reg & mask) == want)
            return 0;
    return -1;
}

int stm32_clock_init(void)
{
    RCC_APB1ENR |= RCC_APB1ENR_PWREN;
    PWR_CR |= PWR_CR_VOS;
    RCC_CR |= RCC_CR_HSEON;
    if (wait_for(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY) != 0)
        return -1;
    RCC_PLLCFGR = PLL_M << RCC_PLLCFGR_PLLM_Pos | PLL_N << RCC_PLLCFGR_PLLN_Pos |
                  0u << RCC_PLLCFGR_PLLP_Pos | RCC_PLLCFGR_PLLSRC_HSE |
                  PLL_Q << RCC_PLLCFGR_PLLQ_Pos;
    RCC_CR |= RCC_CR_PLLON;
    if (wait_for(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY) != 0)
        return -1;
    FLASH_ACR = STM32F405_FLASH_WS << FLASH_ACR_LATENCY_Pos | FLASH_ACR_PRFTEN |
                FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    if (wait_for(&FLASH_ACR, 7u, STM32F405_FLASH_WS) != 0)
        return -1;
    /* the bus dividers first, so that no bus runs above its limit at the switch */
    RCC_CFGR = RCC_CFGR_HPRE_DIV1 | RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2;
    RCC_CFGR |= RCC_CFGR_SW_PLL;
    return wait_for(&RCC_CFGR, RCC_CFGR_SWS_Msk, RCC_CFGR_SWS_PLL);
}
