/* main.c - RISC-V link-only build: the same controller and compiled-in tables as
 * the Cortex-M firmware, stepped at a fixed state; the torques go to a volatile
 * so that nothing is optimised away. Shows the core is not tied to one ISA. */
#include <stddef.h>
#include <stdint.h>

#include "rlarm_ctrl.h"
#include "rlarm_tables_gen.h"

int main(void);
void *memcpy(void *dst, const void *src, size_t n);
void *memset(void *dst, int c, size_t n);

volatile float rlarm_out[RLARM_JOINTS];
volatile uint32_t rlarm_flags;

/* The compiler may emit these for struct copies; freestanding versions. */
void *memcpy(void *dst, const void *src, size_t n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    while (n--)
        *d++ = *s++;
    return dst;
}

void *memset(void *dst, int c, size_t n)
{
    unsigned char *d = dst;
    while (n--)
        *d++ = (unsigned char)c;
    return dst;
}

int main(void)
{
    static ctrl_instance_t c;
    ctrl_limits_t lim;
    float tau[RLARM_JOINTS];
    const float x[RLARM_INPUTS] = {2.6f, 0.0f, 1.0f, 0.0f};
    ctrl_limits_default(&lim);
    if (ctrl_init(&c, &rlarm_tables, &lim) != CTRL_OK)
        return 1;
    rlarm_flags = ctrl_step(&c, x, tau);
    for (int j = 0; j < RLARM_JOINTS; j++)
        rlarm_out[j] = tau[j];
    return 0;
}
