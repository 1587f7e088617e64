/*
 * board.c - the STM32F405 port behind board.h, for the processor-in-the-loop
 * image: USART1 (PA9/PA10, 115200 8N1; qemu's -serial 0) as the link, TIM2's
 * control loop (control_loop.c) at the tables' period.
 *
 * The PIL link is request/response and the host is the plant, so the host's
 * clock, not TIM2's, is the plant's time. The two meet in a one-slot mailbox:
 * board_step (thread mode) posts the state the host sent and sleeps; the next
 * TIM2 tick's loop_sense takes it, the interrupt runs ctrl_step, loop_actuate
 * posts the torques and wakes thread mode, which answers the host. So every step
 * really runs in the timer interrupt, one per tick, on the state sampled for
 * that tick; ticks that find no state (the host still integrating) only count as
 * idle. On a real board loop_sense reads the encoders and never finds none: the
 * loop then runs at the period on its own.
 */
#include <stdint.h>

#include "board.h"
#include "clock.h"
#include "control_loop.h"
#include "cortex_m.h"
#include "rlarm_tables_gen.h"
#include "stm32f405.h"

#define BAUD 115200u

/* The mailbox: EMPTY -> (thread) POSTED -> (interrupt) DONE -> (thread) EMPTY. */
#define MB_EMPTY 0u
#define MB_POSTED 1u
#define MB_DONE 2u
static volatile uint32_t mb_state;
static float mb_x[RLARM_STATE], mb_tau[RLARM_JOINTS];
static uint32_t mb_flags;

/* 20 us .. 4295 s: TIM2 counts microseconds in 32 bits. */
RLARM_STATIC_ASSERT(RLARM_TABLES_DT_US >= 20u, period_fits_the_timer);

const char board_name[] = "stm32f405";

void board_init(void)
{
    if (stm32_clock_init() != 0)
        board_safe_state(BOARD_SAFE_EXCEPTION, 0u); /* no crystal: do not run the arm */
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN;
    RCC_APB2ENR |= RCC_APB2ENR_USART1EN;
    /* PA9, PA10: alternate function (MODER 0b10), AF7 = USART1 */
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 18)) | (0xAu << 18);
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 4)) | (0x77u << 4);
    /* 16x oversampling: BRR = f_PCLK2 / baud, rounded (RM0090 30.3.4: 84 MHz -> 729) */
    USART1_BRR = (STM32F405_PCLK2_HZ + BAUD / 2u) / BAUD;
    USART1_CR1 = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE;
    cm_counter_init();
}

void board_start(ctrl_instance_t *c)
{
    control_loop_start(c, RLARM_TABLES_DT_US);
}

uint32_t board_step(ctrl_instance_t *c, const float x[RLARM_STATE], float tau[RLARM_JOINTS])
{
    (void)c; /* the loop steps the instance board_start gave it */
    for (int i = 0; i < RLARM_STATE; i++)
        mb_x[i] = x[i];
    __asm volatile("dmb" ::: "memory");
    mb_state = MB_POSTED;
    /* Sleep until the tick has run the step; interrupts masked around the test
     * so that the wake-up cannot fall between it and the WFI (a pending
     * interrupt ends WFI even when masked). */
    for (;;) {
        __asm volatile("cpsid i" ::: "memory");
        if (mb_state == MB_DONE)
            break;
        __asm volatile("wfi\n\tcpsie i\n\tisb" ::: "memory");
    }
    __asm volatile("cpsie i" ::: "memory");
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = mb_tau[j];
    const uint32_t flags = mb_flags;
    mb_state = MB_EMPTY;
    return flags;
}

int loop_sense(float x[RLARM_STATE])
{
    if (mb_state != MB_POSTED)
        return 0;
    __asm volatile("dmb" ::: "memory");
    for (int i = 0; i < RLARM_STATE; i++)
        x[i] = mb_x[i];
    return 1;
}

void loop_actuate(const float tau[RLARM_JOINTS], uint32_t flags)
{
    for (int j = 0; j < RLARM_JOINTS; j++)
        mb_tau[j] = tau[j];
    mb_flags = flags;
    __asm volatile("dmb" ::: "memory");
    mb_state = MB_DONE;
}

void board_putc(char c)
{
    while (!(USART1_SR & USART_SR_TXE))
        ;
    USART1_DR = (uint32_t)(unsigned char)c;
}

char board_getc(void)
{
    while (!(USART1_SR & USART_SR_RXNE))
        ;
    return (char)(USART1_DR & 0xFFu);
}
