/*
 * stm32f405.h - the few STM32F405 registers this port uses, at the addresses and
 * with the names of ST's reference manual RM0090 (rev 19): section 2.3 memory
 * map, 5 PWR, 3 FLASH interface, 6/7 RCC, 8 GPIO, 18 TIM2..TIM5, 30 USART.
 * Debian has no CMSIS device package; these are written from the manual.
 *
 * What qemu -M netduinoplus2 (hw/arm/stm32f405_soc.c, qemu 7.2) models of them:
 * USART1..6 and TIM2..TIM5 (the timers at a fixed 48 MHz, whatever RCC says);
 * RCC, FLASH, PWR and GPIO are "unimplemented devices": writes are ignored and
 * reads return 0. The DWT of the core is not modelled either (CYCCNT reads 0).
 */
#ifndef RLARM_STM32F405_H
#define RLARM_STM32F405_H

#include <stdint.h>

#define STM32_REG(a) (*(volatile uint32_t *)(a))

/* ---- PWR (0x40007000) ---- */
#define PWR_CR STM32_REG(0x40007000u)
#define PWR_CR_VOS (1u << 14) /* regulator scale 1: needed for HCLK > 144 MHz */

/* ---- FLASH interface (0x40023C00) ---- */
#define FLASH_ACR STM32_REG(0x40023C00u)
#define FLASH_ACR_LATENCY_Pos 0u /* wait states, 3 bits */
#define FLASH_ACR_PRFTEN (1u << 8)  /* prefetch */
#define FLASH_ACR_ICEN (1u << 9)    /* ART instruction cache */
#define FLASH_ACR_DCEN (1u << 10)   /* ART data cache */

/* ---- RCC (0x40023800) ---- */
#define RCC_CR STM32_REG(0x40023800u)
#define RCC_CR_HSION (1u << 0)
#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_PLLCFGR STM32_REG(0x40023804u)
#define RCC_PLLCFGR_PLLM_Pos 0u  /* input divider, 2..63 */
#define RCC_PLLCFGR_PLLN_Pos 6u  /* VCO multiplier, 50..432 */
#define RCC_PLLCFGR_PLLP_Pos 16u /* system divider: 0 = /2 */
#define RCC_PLLCFGR_PLLSRC_HSE (1u << 22)
#define RCC_PLLCFGR_PLLQ_Pos 24u /* USB/SDIO divider, 2..15 */
#define RCC_CFGR STM32_REG(0x40023808u)
#define RCC_CFGR_SW_PLL (2u << 0)
#define RCC_CFGR_SWS_Msk (3u << 2)
#define RCC_CFGR_SWS_PLL (2u << 2)
#define RCC_CFGR_HPRE_DIV1 (0u << 4)
#define RCC_CFGR_PPRE1_DIV4 (5u << 10)
#define RCC_CFGR_PPRE2_DIV2 (4u << 13)
#define RCC_AHB1ENR STM32_REG(0x40023830u)
#define RCC_AHB1ENR_GPIOAEN (1u << 0)
#define RCC_APB1ENR STM32_REG(0x40023840u)
#define RCC_APB1ENR_TIM2EN (1u << 0)
#define RCC_APB1ENR_PWREN (1u << 28)
#define RCC_APB2ENR STM32_REG(0x40023844u)
#define RCC_APB2ENR_USART1EN (1u << 4)

/* ---- GPIOA (0x40020000): USART1 on PA9 (TX), PA10 (RX), alternate function 7 ---- */
#define GPIOA_MODER STM32_REG(0x40020000u)
#define GPIOA_AFRH STM32_REG(0x40020024u)

/* ---- TIM2 (0x40000000), a 32-bit general-purpose timer on APB1 ---- */
#define TIM2_CR1 STM32_REG(0x40000000u)
#define TIM2_DIER STM32_REG(0x4000000Cu)
#define TIM2_SR STM32_REG(0x40000010u)
#define TIM2_EGR STM32_REG(0x40000014u)
#define TIM2_PSC STM32_REG(0x40000028u)
#define TIM2_ARR STM32_REG(0x4000002Cu)
#define TIM_CR1_CEN (1u << 0)
#define TIM_CR1_URS (1u << 2) /* only an overflow raises the update interrupt, not UG */
#define TIM_DIER_UIE (1u << 0)
#define TIM_SR_UIF (1u << 0)
#define TIM_EGR_UG (1u << 0)
#define TIM2_IRQn 28u

/* ---- USART1 (0x40011000) on APB2: the port's serial link (qemu -serial 0) ---- */
#define USART1_SR STM32_REG(0x40011000u)
#define USART1_DR STM32_REG(0x40011004u)
#define USART1_BRR STM32_REG(0x40011008u)
#define USART1_CR1 STM32_REG(0x4001100Cu)
#define USART_SR_RXNE (1u << 5)
#define USART_SR_TXE (1u << 7)
#define USART_CR1_RE (1u << 2)
#define USART_CR1_TE (1u << 3)
#define USART_CR1_UE (1u << 13)

/* External interrupts of the STM32F405 (RM0090 table 61: positions 0..81). */
#define STM32F405_IRQS 82u

#endif /* RLARM_STM32F405_H */
