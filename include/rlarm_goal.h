/*
 * rlarm_goal.h - the destination as CMAC input (the paper's Section 9.2: a
 * controller that reaches the point it is told, not one learned destination).
 *
 * A goal-conditioned build has RLARM_GOAL_INPUTS = 2 (rlarm_config.h): the CMAC
 * input is the joint state theta_1, thetadot_1, ..., theta_J, thetadot_J followed
 * by two goal inputs, computed here from the joint angles and the destination D
 * in one of two encodings:
 *     GOAL_ENC_ERROR  D - tip(theta), m: the tip-to-destination error;
 *     GOAL_ENC_ABS    D itself, m (no kinematics).
 * The trainer and the controller both call goal_inputs, in float, so host and
 * target compute the same input bits (the core is built with -ffp-contract=off).
 *
 * Kinematics (PAPER-NOTES' frame, extended link by link): shoulder at the origin,
 * x right, y up; link 1's absolute angle from the downward vertical is
 * phi_1 = theta_1, and each further joint turns the next link by -theta_k
 * (theta2's sign convention): phi_k = phi_{k-1} - theta_k. The tip is
 *     sum over k of l_k (sin phi_k, -cos phi_k).
 *
 * Sine and cosine are goal_sincosf's own: a Cody-Waite reduction by pi/2 and
 * Cephes' single-precision kernels, no libm (the core is freestanding), within
 * 1.7e-7 of the true values for |x| < 1e4 rad (9.4e-8 within 200 rad: measured
 * against libm in double). Beyond that, and for NaN or
 * infinities, the sine and cosine are NaN, so that a goal input of a broken
 * sensor is NaN and the CMAC saturates it like any other non-finite input.
 */
#ifndef RLARM_GOAL_H
#define RLARM_GOAL_H

#include <stdint.h>
#include "rlarm_config.h"

/* Encodings of the destination (the tables file stores which one). */
#define GOAL_ENC_ERROR 0u
#define GOAL_ENC_ABS 1u

/* Status codes of goal_geom_check. */
#define GOAL_OK 0
#define GOAL_E_ENC (-1)  /* enc is not a GOAL_ENC_* value */
#define GOAL_E_LINK (-2) /* some link length is not finite and > 0 */

/* How goal inputs are made: the encoding and, for the error, the link lengths. */
typedef struct {
    uint32_t enc;               /* GOAL_ENC_* */
    float link[RLARM_JOINTS];   /* link lengths l_k, m */
} goal_geom_t;

/* GOAL_OK, or the GOAL_E_* code of the first field out of range. */
int goal_geom_check(const goal_geom_t *g);

/* sin x and cos x in float, as described above. */
void goal_sincosf(float x, float *s, float *c);

/* The tip of the arm at joint angles th (rad), m. */
void goal_tip(const goal_geom_t *g, const float th[RLARM_JOINTS], float tip[2]);

#if RLARM_GOAL_INPUTS > 0
/* Fill the goal inputs x[2J], x[2J + 1] from x's joint angles x[0], x[2], ...
 * and the destination dest (m); the joint inputs are left as they are. */
void goal_inputs(const goal_geom_t *g, const float dest[2], float x[RLARM_INPUTS]);
#endif

#endif /* RLARM_GOAL_H */
