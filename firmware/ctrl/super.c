/* super.c - the sensor supervisor (see rlarm_super.h for the checks and the latch). */
#include "rlarm_super.h"

#include <stddef.h>

/* Unroll the joint loops (compile-time counts) into straight-line code on the MCU;
 * GCC-only, a no-op elsewhere. */
#if defined(__GNUC__) && !defined(__clang__)
#define SUPER_UNROLL _Pragma("GCC unroll 8")
#else
#define SUPER_UNROLL
#endif

/* |v| > lim for lim >= 0, as one integer compare on the bits (the order of
 * non-negative floats); a NaN v counts as beyond. Branch-free. */
static inline uint32_t beyond(float v, float lim)
{
    return (uint32_t)((rlarm_f2u(v) & 0x7FFFFFFFu) > rlarm_f2u(lim));
}

void super_reset(super_t *s)
{
    for (int i = 0; i < RLARM_STATE; i++)
        s->prev[i] = 0.0f;
    s->latched = 0u;
    s->frozen = 0u;
    s->have_prev = 0u;
    s->torque_on = 0u;
    s->latched_at = 0u;
    s->seen = 0u;
}

uint32_t super_check(super_t *s, const float x[RLARM_STATE], uint32_t input_flags)
{
    uint32_t path = 0u, jump = 0u, accel = 0u, same = 1u;
    s->seen++;
    SUPER_UNROLL
    for (int j = 0; j < RLARM_JOINTS; j++) {
        const float th = x[2 * j], w = x[2 * j + 1];
        const float th0 = s->prev[2 * j], w0 = s->prev[2 * j + 1];
        const float d = th - th0;
        path |= beyond(d - 0.5f * SUPER_DT * (w + w0), SUPER_POS_TOL);
        jump |= beyond(d, SUPER_RATE_LIMIT * SUPER_DT);
        accel |= beyond(w - w0, SUPER_ACCEL_LIMIT * SUPER_DT);
        same &= (uint32_t)(rlarm_f2u(th) == rlarm_f2u(th0)) & (uint32_t)(rlarm_f2u(w) == rlarm_f2u(w0));
    }
    uint32_t found;
    if (input_flags) {
        found = SUPER_F_INPUT; /* the reading is not kept: the last good one stays */
    } else {
        /* no history: nothing to compare with */
        const uint32_t h = s->have_prev;
        s->frozen = (uint16_t)(h & same & s->torque_on ? s->frozen + 1u : 0u);
        found = h * (path * SUPER_F_PATH | jump * SUPER_F_JUMP | accel * SUPER_F_ACCEL) |
                (s->frozen >= SUPER_FROZEN_STEPS ? SUPER_F_FROZEN : 0u);
        SUPER_UNROLL
        for (int i = 0; i < RLARM_STATE; i++)
            s->prev[i] = x[i];
        s->have_prev = 1u;
    }
    if (found && !s->latched)
        s->latched_at = s->seen;
    s->latched |= found;
    return s->latched;
}

void super_output(super_t *s, const float tau[RLARM_JOINTS])
{
    uint32_t on = 0u;
    for (int j = 0; j < RLARM_JOINTS; j++)
        on |= (uint32_t)(tau[j] != 0.0f);
    s->torque_on = (uint8_t)on;
}
