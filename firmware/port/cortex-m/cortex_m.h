/* cortex_m.h - the few Cortex-M4 core registers the ports use, named as the ARMv7-M
 * Architecture Reference Manual names them (Debian has no CMSIS package). */
#ifndef RLARM_CORTEX_M_H
#define RLARM_CORTEX_M_H

#include <stdint.h>

#define CM_REG(a) (*(volatile uint32_t *)(a))

/* Debug Exception and Monitor Control: TRCENA powers the DWT and ITM. */
#define CM_DEMCR CM_REG(0xE000EDFCu)
#define CM_DEMCR_TRCENA (1u << 24)
/* Data Watchpoint and Trace unit: CYCCNT counts core clock cycles when enabled. */
#define CM_DWT_CTRL CM_REG(0xE0001000u)
#define CM_DWT_CTRL_CYCCNTENA (1u << 0)
#define CM_DWT_CYCCNT CM_REG(0xE0001004u)
/* NVIC: interrupt set-enable registers, 32 interrupts each; priority bytes. */
#define CM_NVIC_ISER(n) CM_REG(0xE000E100u + 4u * (n))
#define CM_NVIC_IPR8(n) (*(volatile uint8_t *)(0xE000E400u + (n)))

/* Enable DEMCR.TRCENA and DWT_CTRL.CYCCNTENA, clear CYCCNT. */
void cm_counter_init(void);

#endif /* RLARM_CORTEX_M_H */
