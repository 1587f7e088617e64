/* clock.h - the STM32F405's clock tree as this port sets it (clock.c). */
#ifndef RLARM_STM32_CLOCK_H
#define RLARM_STM32_CLOCK_H

#include <stdint.h>

/* The board's crystal (HSE), Hz; a multiple of 2 MHz. 8 MHz by default (most
 * STM32F4 boards); override with -DSTM32F405_HSE_HZ=... */
#ifndef STM32F405_HSE_HZ
#define STM32F405_HSE_HZ 8000000u
#endif

#define STM32F405_SYSCLK_HZ 168000000u /* HCLK: the core, the DWT cycle counter */
#define STM32F405_PCLK1_HZ 42000000u   /* APB1 = HCLK / 4 (at most 42 MHz) */
#define STM32F405_PCLK2_HZ 84000000u   /* APB2 = HCLK / 2 (at most 84 MHz): USART1 */
#define STM32F405_FLASH_WS 5u          /* 150 < HCLK <= 168 MHz at 2.7..3.6 V (RM0090 table 10) */

/* TIM2's counter clock. On the part: APB1's prescaler is not 1, so the timers run
 * at 2 x PCLK1 = 84 MHz (RM0090 6.2). qemu's netduinoplus2 has no RCC and clocks
 * TIM2..5 at 48 MHz: the qemu image is built with -DSTM32F405_QEMU=1. */
#if defined(STM32F405_QEMU) && STM32F405_QEMU
#define STM32F405_TIMCLK_HZ 48000000u
#else
#define STM32F405_TIMCLK_HZ (2u * STM32F405_PCLK1_HZ)
#endif

/* HSE -> PLL -> 168 MHz SYSCLK, the bus prescalers, 5 flash wait states with the
 * ART accelerator (prefetch, instruction and data caches). 0, or -1 when the
 * crystal or the PLL did not come up in time (the part then still runs on its
 * 16 MHz HSI: the caller must not start the control loop). */
int stm32_clock_init(void);

#endif /* RLARM_STM32_CLOCK_H */
