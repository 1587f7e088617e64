/*
 * rlarm_super.h - the sensor supervisor of the control step: each reading checked
 * against the last one, so that a sensor that lies (stuck, wrong sign, wrong
 * scale, noisy, late, dead) is flagged instead of being flown on.
 *
 * Freestanding, constant time (no data-dependent loop: RLARM_JOINTS iterations),
 * static state of a few bytes (super_t), no allocation. ctrl_step calls it on every
 * reading (rlarm_ctrl.h), after its own per-reading checks (finite, in the box).
 *
 * Checks, for each joint j, between the previous reading (th', w') and this one
 * (th, w), period dt:
 *   SUPER_F_PATH   |(th - th') - (w + w') dt / 2| > SUPER_POS_TOL: the position did not
 *                  move as the rates say (a stuck encoder with a live rate, a rate that
 *                  reads zero, or has the wrong sign or scale, noise)
 *   SUPER_F_JUMP   |th - th'| > SUPER_RATE_LIMIT * dt: faster than the arm can go
 *   SUPER_F_ACCEL  |w - w'| > SUPER_ACCEL_LIMIT * dt: a rate step no torque can make
 *   SUPER_F_FROZEN every input bit-identical to the last for SUPER_FROZEN_STEPS
 *                  periods in a row while the last output torque was not zero
 *   SUPER_F_INPUT  the control step's own checks failed (a NaN, a value out of the box)
 * Any of them latches: from that step on, every step reports CTRL_FAULT_SENSOR and
 * outputs 0 Nm, and the application enters its safe state. The latch is cleared
 * only by super_reset (ctrl_reset calls it): the application's decision, e.g. after
 * re-homing; the first reading after a reset has no predecessor and is checked by the
 * control step's own tests alone.
 *
 * The tolerances are the largest residuals of clean closed-loop runs (README,
 * "Sensors that lie") times a margin; override them with -D.
 */
#ifndef RLARM_SUPER_H
#define RLARM_SUPER_H

#include <stdint.h>
#include "rlarm_config.h"

#ifndef RLARM_CTRL_SUPER
#define RLARM_CTRL_SUPER 1 /* 1: the supervisor runs in ctrl_step (the default) */
#endif
#ifndef SUPER_DT
#define SUPER_DT 0.02f /* s: the control period */
#endif
#ifndef SUPER_POS_TOL
#define SUPER_POS_TOL 0.02f /* rad: position against the rates' trapezoid, per period */
#endif
#ifndef SUPER_RATE_LIMIT
#define SUPER_RATE_LIMIT 50.0f /* rad/s: no joint moves faster */
#endif
#ifndef SUPER_ACCEL_LIMIT
#define SUPER_ACCEL_LIMIT 2000.0f /* rad/s^2: no torque accelerates a joint faster */
#endif
#ifndef SUPER_FROZEN_STEPS
#define SUPER_FROZEN_STEPS 3u /* periods of bit-identical readings under torque */
#endif

/* What the supervisor found (super_t.latched). */
#define SUPER_F_PATH 0x1u
#define SUPER_F_JUMP 0x2u
#define SUPER_F_ACCEL 0x4u
#define SUPER_F_FROZEN 0x8u
#define SUPER_F_INPUT 0x10u

/* The supervisor's state: 32 bytes for J = 2. */
typedef struct {
    float prev[RLARM_STATE];  /* the previous reading (the joint state) */
    uint32_t latched;         /* SUPER_F_* found since the reset; 0 = all well */
    uint16_t frozen;          /* periods in a row of bit-identical readings */
    uint8_t have_prev;        /* 1 once prev holds a reading */
    uint8_t torque_on;        /* 1 when the last output torque was not zero */
    uint32_t latched_at;      /* readings since the reset when it latched (1 = the first) */
    uint32_t seen;            /* readings since the reset */
} super_t;

/* Forget the history and clear the latch. */
void super_reset(super_t *s);

/* Check reading x (the RLARM_STATE joint values; a goal build's goal inputs are
 * the controller's, not a sensor's), the control step's own fault flags of it being input_flags;
 * returns SUPER_F_* latched so far (0: the reading may be used). */
uint32_t super_check(super_t *s, const float x[RLARM_STATE], uint32_t input_flags);

/* Record the torque output for the reading just checked (for SUPER_F_FROZEN). */
void super_output(super_t *s, const float tau[RLARM_JOINTS]);

#endif /* RLARM_SUPER_H */
