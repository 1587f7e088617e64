/* semihost.c - ARM semihosting by BKPT 0xAB (r0 = operation, r1 = argument). */
#include "semihost.h"

#include <stdint.h>

#define SYS_WRITE0 0x04u
#define SYS_EXIT 0x18u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

static uint32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write0(const char *s)
{
    (void)semihost_call(SYS_WRITE0, s);
}

void semihost_exit(int status)
{
    (void)semihost_call(SYS_EXIT, (const void *)(uintptr_t)(status == 0
                                                                ? ADP_STOPPED_APPLICATION_EXIT
                                                                : ADP_STOPPED_RUNTIME_ERROR));
    for (;;)
        __asm volatile("wfi");
}
