/* super.c - the sensor supervisor (see rlarm_super.h for the checks and the latch). */
#include "rlarm_super.h"

#include <stddef.h>

static float abs_f(float v)
{
    return v < 0.0f ? -v : v;
}

/* Bits of a float, to compare readings exactly (a NaN never reaches here). */
static uint32_t bits(float v)
{
    union {
        float f;
        uint32_t u;
    } b;
    b.f = v;
    return b.u;
}

void super_reset(super_t *s)
{
    for (int i = 0; i < RLARM_INPUTS; i++)
        s->prev[i] = 0.0f;
    s->latched = 0u;
    s->frozen = 0u;
    s->have_prev = 0u;
    s->torque_on = 0u;
    s->latched_at = 0u;
    s->seen = 0u;
}

uint32_t super_check(super_t *s, const float x[RLARM_INPUTS], uint32_t input_flags)
{
    uint32_t found = input_flags ? SUPER_F_INPUT : 0u;
    s->seen++;
    if (!found && s->have_prev) {
        uint32_t same = 1u;
        for (int j = 0; j < RLARM_JOINTS; j++) {
            const float th = x[2 * j], w = x[2 * j + 1];
            const float th0 = s->prev[2 * j], w0 = s->prev[2 * j + 1];
            const float d = th - th0;
            if (abs_f(d - 0.5f * (w + w0) * SUPER_DT) > SUPER_POS_TOL)
                found |= SUPER_F_PATH;
            if (abs_f(d) > SUPER_RATE_LIMIT * SUPER_DT)
                found |= SUPER_F_JUMP;
            if (abs_f(w - w0) > SUPER_ACCEL_LIMIT * SUPER_DT)
                found |= SUPER_F_ACCEL;
            same &= (uint32_t)(bits(th) == bits(th0) && bits(w) == bits(w0));
        }
        s->frozen = (uint16_t)(same && s->torque_on ? s->frozen + 1u : 0u);
        if (s->frozen >= SUPER_FROZEN_STEPS)
            found |= SUPER_F_FROZEN;
    }
    if (!input_flags) {
        for (int i = 0; i < RLARM_INPUTS; i++)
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
