/*
 * rlarm_config.h - every compile-time size of the freestanding core, in one place.
 *
 * Each limit can be overridden with -DNAME=value; the checks at the end reject
 * inconsistent choices at compile time. A 3-link arm is RLARM_JOINTS=3: the core
 * then takes 6 inputs and gives 3 torques without any change to its code.
 */
#ifndef RLARM_CONFIG_H
#define RLARM_CONFIG_H

#include <stdint.h>

/* Joints of the arm; the state has an angle (rad) and a rate (rad/s) per joint. */
#ifndef RLARM_JOINTS
#define RLARM_JOINTS 2
#endif

/* Goal inputs after the joint state: 0 (one learned destination, the paper) or 2
 * (the destination is an input: rlarm_goal.h, a goal-conditioned build). */
#ifndef RLARM_GOAL_INPUTS
#define RLARM_GOAL_INPUTS 0
#endif

/* The joint state: theta_1, thetadot_1, ..., theta_J, thetadot_J (the paper's x). */
#define RLARM_STATE (2 * RLARM_JOINTS)

/* CMAC inputs: the joint state, then the RLARM_GOAL_INPUTS goal inputs. */
#define RLARM_INPUTS (RLARM_STATE + RLARM_GOAL_INPUTS)

/* Functions a CMAC cell holds, in this order: V, mu_1..mu_J, sigma_1..sigma_J. */
#define RLARM_FUNCS (1 + 2 * RLARM_JOINTS)
#define RLARM_F_V 0
#define RLARM_F_MU(j) (1 + (j))
#define RLARM_F_SIGMA(j) (1 + RLARM_JOINTS + (j))

/* Quantizing functions (tilings) per CMAC, the paper's K (Section 4.1). */
#ifndef RLARM_CMAC_K
#define RLARM_CMAC_K 4
#endif

/* Largest table, in cells (one cell holds RLARM_FUNCS weights). Case 2 needs
 * 20,736 cells direct; 32,768 also holds every hashed size we try. */
#ifndef RLARM_CMAC_CAPACITY
#define RLARM_CMAC_CAPACITY 32768u
#endif

/* Longest queue of past states the traces reach back over (Section 8.1: 5). */
#ifndef RLARM_QUEUE_MAX
#define RLARM_QUEUE_MAX 8
#endif

#if RLARM_JOINTS < 1 || RLARM_JOINTS > 8
#error "RLARM_JOINTS must be 1..8"
#endif
#if RLARM_GOAL_INPUTS != 0 && RLARM_GOAL_INPUTS != 2
#error "RLARM_GOAL_INPUTS must be 0 or 2"
#endif
#if RLARM_CMAC_K < 1 || RLARM_CMAC_K > 64
#error "RLARM_CMAC_K must be 1..64"
#endif
#if (RLARM_CMAC_CAPACITY & (RLARM_CMAC_CAPACITY - 1u)) != 0
#error "RLARM_CMAC_CAPACITY must be a power of two"
#endif
#if RLARM_CMAC_CAPACITY < RLARM_CMAC_K
#error "RLARM_CMAC_CAPACITY must hold at least one cell per tiling"
#endif
#if RLARM_QUEUE_MAX < 1 || RLARM_QUEUE_MAX > 32
#error "RLARM_QUEUE_MAX must be 1..32"
#endif

/* Unroll a loop of a compile-time count (K, inputs, joints), so that the
 * controller's step is straight-line code on the MCU; GCC-only, a no-op elsewhere. */
#if defined(__GNUC__) && !defined(__clang__)
#define RLARM_UNROLL _Pragma("GCC unroll 64")
#else
#define RLARM_UNROLL
#endif
/* Inline even at -Os (the step's helpers, whose constants fold only when inlined). */
#if defined(__GNUC__)
#define RLARM_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define RLARM_ALWAYS_INLINE inline
#endif

/* The bits of an IEEE single, and back (type punning through a union is defined
 * in C99): the control step's integer compares, the supervisor, the PIL link. */
static inline uint32_t rlarm_f2u(float v)
{
    union {
        float f;
        uint32_t u;
    } c;
    c.f = v;
    return c.u;
}
static inline float rlarm_u2f(uint32_t v)
{
    union {
        float f;
        uint32_t u;
    } c;
    c.u = v;
    return c.f;
}

/* C99 static assertion (negative array size on failure), as nanopb's pb.h. */
#define RLARM_STATIC_ASSERT(cond, name) typedef char rlarm_static_assert_##name[(cond) ? 1 : -1]

#endif /* RLARM_CONFIG_H */
