/* vectors.c - the STM32F405's 82 external interrupt vectors (RM0090 table 61),
 * after the 16 system vectors of cortex-m/startup.c. Only TIM2 (position 28) is
 * used; any other interrupt is unexpected and enters the fault path. */
#include <stdint.h>

#include "stm32f405.h"

void Fault_Handler(void);
void TIM2_IRQHandler(void);

typedef void (*vector_t)(void);

/* Position p of the table: TIM2's handler at 28, Fault_Handler elsewhere. */
#define V(p) ((p) == TIM2_IRQn ? TIM2_IRQHandler : Fault_Handler)
#define V8(p) V(p), V(p + 1u), V(p + 2u), V(p + 3u), V(p + 4u), V(p + 5u), V(p + 6u), V(p + 7u)

__attribute__((section(".vectors.irq"), used)) static const vector_t irq_vectors[STM32F405_IRQS] = {
    V8(0u), V8(8u), V8(16u), V8(24u), V8(32u), V8(40u), V8(48u), V8(56u), V8(64u), V8(72u),
    V(80u), V(81u)};
