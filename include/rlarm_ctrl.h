/*
 * rlarm_ctrl.h - the freestanding control loop: trained CMAC tables in, torques out.
 *
 * CMSIS-DSP's PID is the model: a transparent instance, ctrl_init / ctrl_reset /
 * ctrl_step. The tables are a caller-owned descriptor (ctrl_tables_t): the CMAC
 * layout, the number format and const pointers to one array per function. The
 * same code runs on the host (unit tests, and the host reference of the
 * processor-in-the-loop test) and on the MCU, where the descriptor and its arrays
 * come from the header tools/rlarm_export.py generates and live in flash.
 *
 * One greedy step, tau_j = mu_j(x) (the paper's policy without exploration):
 *   0. (goal builds, RLARM_GOAL_INPUTS = 2) ctrl_step takes the RLARM_STATE joint
 *      readings; the CMAC input x is those followed by the goal inputs that
 *      goal_inputs (rlarm_goal.h) computes from the angles, the tables' goal
 *      geometry and the destination of the latest successful ctrl_set_dest: the
 *      trainer's function, so host and MCU form the same input bits. Steps 1 and 5
 *      check the joint readings only; the goal inputs are finite and inside the
 *      box ctrl_init checked (|D_i| <= dest_max, the tip within the links' reach).
 *      Until a destination is set, every step faults (CTRL_FAULT_NODEST).
 *   1. validate x: every input finite; angle j in [th_min_j, th_max_j] (the joint
 *      box plus a margin), |rate j| <= rate_max; exactly, in float arithmetic,
 *      |x_i - mid_i| <= half_i with mid = (lo + hi) / 2, half = (hi - lo) / 2 of
 *      the accepted range. Otherwise tau = 0 and a fault flag.
 *   2. the K tiles of x: the cells cmac_tiles (rlarm_cmac.h) gives, computed the
 *      short way: the fine cell f_i once per input by float-to-int truncation and
 *      an integer clamp to [0, K (q_i - 1)] (the same elements as cmac's
 *      floor-and-clamp for any u > -2^31; ctrl_init requires the accepted box to
 *      keep |u| < 2^15), then element (f_i + k) / K of tiling k needs no clamp.
 *      Two inputs share a 32-bit word (16-bit lanes: halfword SIMD on Cortex-M4/M7,
 *      the same integers in plain C elsewhere), so K must be a power of two and
 *      K * q_i <= 2^15 (direct strides too below 2^15).
 *   3. mu_j = sum over the K tiles, in tiling order 0..K-1:
 *        float32 tables: acc = mu_j[tile_0]; acc += mu_j[tile_k], k = 1..K-1
 *                        (cmac_read's order, so host and MCU agree bit for bit;
 *                        cmac_read starts from 0.0f, which differs only when all K
 *                        weights are -0: -0 here, +0 there);
 *        int16 tables:   mu_j = (float)(sum of the K int16 values as int32) * scale_j
 *                        (an exact integer sum, one rounding);
 *        int8 tables:    the same with int8 values.
 *   4. tau_j = mu_j saturated to [-torque_max, +torque_max]; a non-finite mu_j
 *      (a corrupted table) gives tau = 0 and CTRL_FAULT_TABLE. One integer compare
 *      of the sum's bits finds all three cases; a step that saturates or faults
 *      leaves the fast path there.
 *   5. the sensor supervisor (rlarm_super.h, on unless super_on = 0) checks x against
 *      the previous reading; once it latches, every step gives tau = 0 and
 *      CTRL_FAULT_SENSOR (with the step's other flags) until ctrl_reset.
 * No allocation, no I/O, no data-dependent loop: every loop runs RLARM_INPUTS,
 * RLARM_CMAC_K or RLARM_JOINTS times.
 *
 * Two builds of the same code: on the host the layout and the format come from
 * the descriptor at run time (one fast path per format and direct/hashed, chosen
 * in ctrl_init); the firmware compiles with RLARM_CTRL_FIXED=1 and the generated
 * rlarm_tables_gen.h on its include path, and ctrl.c then takes lo, K / width, q,
 * the strides and the size as compile-time constants and compiles only the
 * exported format's path. Its ctrl_init derives the layout from the descriptor
 * as the host does and refuses (CTRL_E_BUILD) one that is not the compiled-in one.
 *
 * Int16 and int8 quantization (tools/rlarm_export.py and any C re-quantization
 * agree on every integer; all in IEEE double), with M = 32767 (int16) or 127 (int8):
 *   scale = max_cell |w| / M   (1.0 when the table is all zero)
 *   q     = sign(w) * floor(|w| / scale + 0.5), saturated to [-M, M]
 *   the descriptor's scale is (float)scale; dequantized w' = q * scale, so
 *   |w - w'| <= scale / 2 per weight and <= K * scale / 2 per function output.
 *   The sum of K <= 64 such integers is below 2^24: exact in float, so the step's
 *   mu is (float)(sum) * scale, one rounding, on every target, and so is the host's
 *   evaluation of the dequantized table when it sums the integers the same way.
 *
 * On-line learning (compile with -DRLARM_CTRL_LEARN=1): ctrl_learn_init copies the
 * tables into a caller-owned RAM table of float weights, cell-major as the core
 * expects, and ctrl_learn_step runs the core agent on it (rlarm_agent.h: the same
 * agent_step as the trainer's, so the same states, rewards and seed give the same
 * weights), one control step per call.
 */
#ifndef RLARM_CTRL_H
#define RLARM_CTRL_H

#include <stddef.h>
#include <stdint.h>
#include "rlarm_config.h"
#include "rlarm_cmac.h"
#include "rlarm_goal.h"
#include "rlarm_super.h"

#ifndef RLARM_CTRL_LEARN
#define RLARM_CTRL_LEARN 0
#endif
/* 1: the firmware's build, whose ctrl.c takes the layout and format from the
 * generated rlarm_tables_gen.h (on its include path) and compiles only that path of
 * the step; 0: the layout and format come at run time from the descriptor. */
#ifndef RLARM_CTRL_FIXED
#define RLARM_CTRL_FIXED 0
#endif
#if RLARM_CTRL_LEARN
#include "rlarm_agent.h"
#endif

/* Version of the descriptor the generated headers fill; a header of another
 * version stops the build with #error. */
#define CTRL_TABLES_VERSION 3

/* Default sensor and actuator limits of the default scenario (PAPER-NOTES): the
 * joint box pi/4..7pi/4, -3pi/4..3pi/4 rad widened by a margin, a rate bound well
 * above any the trained arm reaches, and the torque limit. Override with -D. */
#ifndef RLARM_CTRL_TH1_MIN
#define RLARM_CTRL_TH1_MIN 0.685398163f /* rad: pi/4 - 0.1 */
#endif
#ifndef RLARM_CTRL_TH1_MAX
#define RLARM_CTRL_TH1_MAX 5.597787144f /* rad: 7pi/4 + 0.1 */
#endif
#ifndef RLARM_CTRL_TH2_MIN
#define RLARM_CTRL_TH2_MIN (-2.456194490f) /* rad: -3pi/4 - 0.1 */
#endif
#ifndef RLARM_CTRL_TH2_MAX
#define RLARM_CTRL_TH2_MAX 2.456194490f /* rad: 3pi/4 + 0.1 */
#endif
#ifndef RLARM_CTRL_RATE_MAX
#define RLARM_CTRL_RATE_MAX 100.0f /* rad/s */
#endif
#ifndef RLARM_CTRL_TORQUE_MAX
#define RLARM_CTRL_TORQUE_MAX 20.0f /* Nm */
#endif
/* Goal builds: the largest accepted |D_x| and |D_y| of a destination, m (the
 * two-link arm reaches 0.48 m from the shoulder; a destination beyond its reach
 * is accepted and simply not reached). */
#ifndef RLARM_CTRL_DEST_MAX
#define RLARM_CTRL_DEST_MAX 1.0f
#endif

/* Number formats of the tables. */
#define CTRL_FMT_F32 0u /* float32 weights */
#define CTRL_FMT_I16 1u /* int16 weights with a per-table scale */
#define CTRL_FMT_I8 2u  /* int8 weights with a per-table scale */

/* Status codes: 0 for success, negative for errors. */
#define CTRL_OK 0
#define CTRL_E_LAYOUT (-1) /* cmac_layout_init refused lo, width, q or size, or some
                              K * q_i (or a direct stride) exceeds the step's 2^15 lanes */
#define CTRL_E_HASHED (-2) /* the descriptor's hashed flag disagrees with its layout */
#define CTRL_E_FORMAT (-3) /* unknown format, or a mu table (or its scale) missing */
#define CTRL_E_LIMITS (-4) /* a limit or a limit's width not finite, min > max, a bound
                              not > 0, or so far outside the CMAC that its fine cell
                              reaches +/-2^15 */
#define CTRL_E_LEARN (-5)  /* learning needs all RLARM_FUNCS tables, or bad params */
#define CTRL_E_CRC (-6)    /* the arrays' CRC-32 is not the descriptor's crc32: corrupted
                              flash (or tables edited after export) */
#define CTRL_E_BUILD (-7)  /* a firmware built for a fixed layout (RLARM_CTRL_FIXED) was given
                              tables of another layout or format */
#define CTRL_E_GOAL (-8)   /* goal build: the tables' goal geometry is refused by
                              goal_geom_check (rlarm_goal.h) */
#define CTRL_E_DEST (-9)   /* ctrl_set_dest: a coordinate not finite or beyond +/- dest_max */

/* Fault flags of one step (ORed; 0 = a good step). A step with any flag outputs 0 Nm. */
#define CTRL_FAULT_NONFINITE 0x1u /* some input is NaN or infinite */
#define CTRL_FAULT_RANGE 0x2u     /* some input outside the accepted box */
#define CTRL_FAULT_TABLE 0x4u     /* a table gave a non-finite (or, int16, overflowing) torque */
#define CTRL_FAULT_SENSOR 0x8u    /* the sensor supervisor has latched (rlarm_super.h):
                                     every step until ctrl_reset */
#define CTRL_FAULT_NODEST 0x10u   /* goal build: no destination set yet (ctrl_set_dest) */

/* Trained tables, as compiled in (flash) or loaded (host). Read-only. */
typedef struct {
    uint32_t version;                     /* CTRL_TABLES_VERSION */
    float lo[RLARM_INPUTS];               /* CMAC lower bound of input i (rad, rad/s) */
    float width[RLARM_INPUTS];            /* quantizing interval of input i */
    uint32_t q[RLARM_INPUTS];             /* resolution elements of input i */
    uint32_t size;                        /* cells per function table */
    uint32_t hashed;                      /* 1 when hashed (must match the layout) */
    uint32_t format;                      /* CTRL_FMT_F32, CTRL_FMT_I16 or CTRL_FMT_I8 */
    const float *f32[RLARM_FUNCS];        /* per function f (RLARM_F_*): size floats, or NULL */
    const int16_t *i16[RLARM_FUNCS];      /* per function f: size int16, or NULL */
    const int8_t *i8[RLARM_FUNCS];        /* per function f: size int8, or NULL */
    float scale[RLARM_FUNCS];             /* int16, int8: value of one unit of function f's table */
    float dt;                             /* s: the control period the tables were trained
                                             for; ctrl_step must be called every dt */
    uint32_t crc32;                       /* ctrl_tables_crc32 of the arrays, checked by
                                             ctrl_init */
#if RLARM_GOAL_INPUTS > 0
    goal_geom_t goal;                     /* how the goal inputs are made (rlarm_goal.h) */
#endif
} ctrl_tables_t;

/* What the controller accepts and outputs. */
typedef struct {
    float th_min[RLARM_JOINTS]; /* lowest accepted angle of joint j, rad */
    float th_max[RLARM_JOINTS]; /* highest accepted angle of joint j, rad */
    float rate_max;             /* largest accepted |rate|, rad/s */
    float torque_max;           /* output saturation, Nm */
#if RLARM_GOAL_INPUTS > 0
    float dest_max;             /* largest accepted |D_x|, |D_y| of a destination, m */
#endif
} ctrl_limits_t;

/* The layout as the step uses it, two inputs per 32-bit word: input 2p in the low
 * 16-bit lane, input 2p+1 in the high one (both lanes non-negative and < 2^15, so
 * that halfword SIMD arithmetic, or the same in plain C, computes all of them at
 * once). ctrl_init derives it from the descriptor; a firmware built with
 * RLARM_CTRL_FIXED=1 has it as constants of the generated tables header, and its
 * ctrl_init refuses (CTRL_E_BUILD) a descriptor that derives anything else. */
typedef struct {
    float lo[RLARM_INPUTS];               /* CMAC lower bound of input i */
    float scale[RLARM_INPUTS];            /* K / width[i] */
    uint32_t top2[RLARM_INPUTS / 2];      /* lanes K * (q_i - 1): the last element's first fine cell */
    uint32_t stride2[RLARM_INPUTS / 2];   /* lanes stride_i (direct; 0 when hashed) */
    uint32_t kcells;                      /* K * cells of one tiling (direct; 0 when hashed) */
    uint32_t mask;                        /* size - 1 (hashed; 0 when direct) */
    uint32_t hashed;                      /* 1 when hashed */
    uint32_t format;                      /* CTRL_FMT_* */
} ctrl_fast_t;

/* The controller; the caller owns it and the tables it points to. */
typedef struct {
    cmac_layout_t layout;     /* the CMAC, from the descriptor */
    ctrl_fast_t fast;         /* the step's packed layout, from the descriptor */
    const ctrl_tables_t *tab; /* the tables */
    const void *mu[RLARM_JOINTS];   /* the mu table of joint j (float, int16 or int8, as tab->format) */
    float mu_scale[RLARM_JOINTS];   /* int16, int8: the value of one unit of mu_j's table */
    ctrl_limits_t lim;        /* limits, checked */
    float in_lo[RLARM_INPUTS]; /* accepted lower bound of input i (from lim; goal inputs:
                                  the bound of every value they can take) */
    float in_hi[RLARM_INPUTS]; /* accepted upper bound of input i (as in_lo) */
    float in_mid[RLARM_STATE];    /* (in_lo + in_hi) / 2: centre of the accepted range */
    uint32_t in_half2[RLARM_STATE]; /* bits of (in_hi - in_lo) / 2, the half-width, shifted left by 1 */
    uint32_t tmax2;             /* bits of torque_max shifted left by 1 */
    uint32_t path;              /* fast path of the step: the CTRL_FMT_*, plus 4 when hashed */
#if RLARM_GOAL_INPUTS > 0
    goal_geom_t goal;         /* the tables' goal geometry, checked */
    float dest[2];            /* the destination D, m (ctrl_set_dest) */
    uint32_t have_dest;       /* 1 once ctrl_set_dest has accepted one */
#endif
    uint32_t steps;           /* steps since reset */
    uint32_t faults;          /* faulted steps since reset */
    uint32_t last_fault;      /* CTRL_FAULT_* flags of the latest step */
    super_t super;            /* the sensor supervisor (rlarm_super.h) */
    uint32_t super_on;        /* 1 (ctrl_init's default, RLARM_CTRL_SUPER): it runs */
#if RLARM_CTRL_LEARN
    agent_t agent;            /* the core agent; agent.learner.w is the RAM table */
    uint32_t learning;        /* 1 once ctrl_learn_init has attached the agent */
#endif
} ctrl_instance_t;

/* CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of n bytes at data, continuing
 * from crc (start with 0); crc32("123456789") = 0xCBF43926. */
uint32_t ctrl_crc32(uint32_t crc, const void *data, size_t n);

/* The CRC-32 a descriptor's crc32 must hold: ctrl_crc32 over (goal builds first
 * the goal geometry: enc as a u32, then the link lengths as floats) and, for f = 0 ..
 * RLARM_FUNCS - 1 and only the functions present in tab->format, the bytes (in
 * memory order: little-endian on every target of rlarm) of the float32 array f,
 * or of the int16 (int8) scale f followed by the int16 (int8) array f. The exporter writes the
 * same value (RLARM_TABLES_ARRAYS_CRC32); a host that builds a descriptor in RAM
 * sets crc32 = ctrl_tables_crc32(tab) once its arrays are final. */
uint32_t ctrl_tables_crc32(const ctrl_tables_t *tab);

/* The RLARM_CTRL_* defaults above. */
void ctrl_limits_default(ctrl_limits_t *lim);

/* Attach tables tab and limits lim (copied) to c and reset it. CTRL_OK, or a
 * CTRL_E_* code (c is then unusable). It reads every array once, for the CRC
 * check (CTRL_E_CRC): call it at boot, not in the control loop. */
int ctrl_init(ctrl_instance_t *c, const ctrl_tables_t *tab, const ctrl_limits_t *lim);

/* Zero the counters, reset the sensor supervisor (its latch cleared) and, when
 * learning, forget the pending visit and traces. A goal build keeps its destination. */
void ctrl_reset(ctrl_instance_t *c);

/* The K cells of x, equal to cmac_tiles(&c->layout, x, tiles) for every x inside
 * the accepted box (ctrl_step's fast path; exposed for the tests). */
void ctrl_tiles(const ctrl_instance_t *c, const float x[RLARM_INPUTS], uint32_t tiles[RLARM_CMAC_K]);

#if RLARM_GOAL_INPUTS > 0
/* Goal builds: the destination D (m) of the following steps, called when the
 * target changes (not in the control loop's fast path: it validates). CTRL_OK; or
 * CTRL_E_DEST, when a coordinate is not finite or |D_i| > lim.dest_max, and the
 * previous destination (or none) stays. */
int ctrl_set_dest(ctrl_instance_t *c, const float dest[2]);
#endif

/* One greedy control step. x = (th_1, thdot_1, ..., th_J, thdot_J) in rad and
 * rad/s (the RLARM_STATE joint readings; a goal build adds the goal inputs itself);
 * tau receives J torques in Nm, each finite and within +/- torque_max.
 * Returns the CTRL_FAULT_* flags (0 for a good step; tau = 0 otherwise). */
uint32_t ctrl_step(ctrl_instance_t *c, const float x[RLARM_STATE], float tau[RLARM_JOINTS]);

/* Quantize n float weights w[0], w[stride], ... into q as the exporter does (see
 * the top of this file) and return the float32 scale. Double arithmetic: meant for
 * the host, or for re-quantizing RAM tables on the device after learning. The
 * weights must be finite. */
float ctrl_quantize_i16(const float *w, uint32_t stride, uint32_t n, int16_t *q);
/* The same for int8 (M = 127). */
float ctrl_quantize_i8(const float *w, uint32_t stride, uint32_t n, int8_t *q);

#if RLARM_CTRL_LEARN
/* The seed of the exploration noise of the processor-in-the-loop learn images
 * (firmware/pil/pil.c) and of their host reference (`rlarm pil --learn`). */
#define CTRL_LEARN_SEED 1u

/* Start on-line learning: copy every function of the tables (all RLARM_FUNCS must
 * be present; int16 and int8 ones are dequantized) into w (tab->size * RLARM_FUNCS floats,
 * caller-owned RAM) and attach the core agent with params p and the noise seeded
 * (seed, AGENT_PRNG_STREAM). CTRL_OK or CTRL_E_LEARN. */
int ctrl_learn_init(ctrl_instance_t *c, const learner_params_t *p, float *w, uint64_t seed);

/* One on-line learning step at state x, r being the reward of the transition that
 * led to x and `end` how it ended (AGENT_GO, AGENT_TERMINAL or AGENT_TIMEOUT, as
 * agent_step): agent_step(x, r, end), the sampled torques saturated for the output.
 * A fault, a terminal or a timeout step gives tau = 0 and ends the trial; a faulted
 * reading is not learnt from (the pending visit is dropped). Any other `end` is
 * taken as AGENT_TERMINAL. Returns the fault flags. */
uint32_t ctrl_learn_step(ctrl_instance_t *c, const float x[RLARM_STATE], float r, int end,
                         float tau[RLARM_JOINTS]);
#endif

#endif /* RLARM_CTRL_H */
