/* control_loop.c - TIM2 drives the control step (see control_loop.h). */
#include "control_loop.h"

#include "board.h"
#include "clock.h"
#include "cortex_m.h"
#include "stm32f405.h"

void TIM2_IRQHandler(void);

control_loop_stats_t control_loop_stats;
static ctrl_instance_t *loop_ctrl;

void control_loop_start(ctrl_instance_t *c, uint32_t period_us)
{
    loop_ctrl = c;
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN;
    /* A 1 MHz count (TIM2 is 32 bits wide): the reload is the period in us. */
    TIM2_PSC = STM32F405_TIMCLK_HZ / 1000000u - 1u;
    TIM2_ARR = period_us - 1u;
    TIM2_CR1 = TIM_CR1_URS;
    TIM2_EGR = TIM_EGR_UG; /* load PSC; with URS no update interrupt for it */
    TIM2_SR = ~TIM_SR_UIF;
    TIM2_DIER = TIM_DIER_UIE;
    CM_NVIC_IPR8(TIM2_IRQn) = CONTROL_LOOP_PRIO;
    CM_NVIC_ISER(TIM2_IRQn / 32u) = 1u << (TIM2_IRQn % 32u);
    TIM2_CR1 = TIM_CR1_URS | TIM_CR1_CEN;
    /* qemu 7.2's TIM2 arms its alarm on a write of ARR, PSC, CNT or EGR.UG and
     * raises interrupts only while CEN and UIE are set: arm it now that they are
     * (on the part this UG only restarts the count, again without an interrupt). */
    TIM2_EGR = TIM_EGR_UG;
}

void TIM2_IRQHandler(void)
{
    control_loop_stats_t *s = &control_loop_stats;
    float x[RLARM_STATE], tau[RLARM_JOINTS];
    TIM2_SR = ~TIM_SR_UIF; /* rc_w0: writing 0 clears UIF, 1 leaves the others */
    const uint32_t tick = s->ticks + 1u;
    s->ticks = tick;
    if (!loop_sense(x)) {
        s->idle = s->idle + 1u;
        return;
    }
    const uint32_t c0 = CM_DWT_CYCCNT;
    const uint32_t flags = ctrl_step(loop_ctrl, x, tau);
    const uint32_t cycles = CM_DWT_CYCCNT - c0;
    loop_actuate(tau, flags);
    s->steps = s->steps + 1u;
    s->cycles = cycles;
    if (cycles > s->cycles_max)
        s->cycles_max = cycles;
    if (TIM2_SR & TIM_SR_UIF)
        board_safe_state(BOARD_SAFE_OVERRUN, tick);
}
