/*
 * rlarm_cmac.h - CMAC tile coding (Tham & Prager, Section 4; Albus 1981).
 *
 * A layout describes RLARM_INPUTS inputs; input i has a lower bound lo[i], a
 * quantizing interval width[i] (the width of one resolution element) and q[i]
 * resolution elements per quantizing function. The RLARM_CMAC_K quantizing
 * functions (tilings) are offset from each other by width/K (Section 4.1), so
 * the quantizing resolution is width/K.
 *
 * Quantization of one input, exactly (float arithmetic, no fused multiply-add):
 *     f = floor((x - lo) * (K / width))     the fine cell, clamped to [0, K*q - 1];
 *                                           NaN and -inf give 0, +inf gives K*q - 1
 *     element of tiling k = min((f + k) / K, q - 1)      (integer division)
 * so every input value, finite or not, selects an element inside [0, q-1], and
 * inputs beyond the covered range saturate at the edge elements.
 *
 * Cell of tiling k (one per tiling: the K tiles of a state):
 *   - direct, when size >= K * prod(q): k * prod(q) + sum_i element_i * stride_i,
 *     stride_0 = 1 and stride_{i+1} = stride_i * q_i (no collisions: the paper's CMAC);
 *   - hashed, otherwise (size must then be a power of two):
 *     cmac_hash(k, elements) & (size - 1).
 * cmac_hash is 32-bit FNV-1a over the words k, element_0, ..., element_{N-1}
 * (each word fed as one 32-bit value: h = (h ^ w) * 16777619, from h = 2166136261),
 * finished with the murmur3 fmix32 avalanche. Unsigned arithmetic only, so every
 * target computes the same cell.
 *
 * The output of a function is the sum of the K weights its tiles index; a cell
 * stores the RLARM_FUNCS weights of V, mu_j and sigma_j side by side, so one set
 * of tiles per state serves all five functions with K cache lines at most.
 */
#ifndef RLARM_CMAC_H
#define RLARM_CMAC_H

#include <stdint.h>
#include "rlarm_config.h"

/* Status codes: 0 for success, negative for errors. */
#define CMAC_OK 0
#define CMAC_E_Q (-1)     /* some q[i] is 0 or above 65535 */
#define CMAC_E_WIDTH (-2) /* some width[i] is not finite and > 0, or lo[i] not finite */
#define CMAC_E_SIZE (-3)  /* size is 0, above RLARM_CMAC_CAPACITY, or hashed and not a power of two */

/* Geometry of a CMAC; fill with cmac_layout_init, then treat as read-only. */
typedef struct {
    float lo[RLARM_INPUTS];        /* lower bound of input i (rad or rad/s) */
    float width[RLARM_INPUTS];     /* quantizing interval of input i (same unit) */
    uint32_t q[RLARM_INPUTS];      /* resolution elements per tiling of input i */
    uint32_t size;                 /* cells in the table, <= RLARM_CMAC_CAPACITY */
    uint32_t hashed;               /* 1 when K * prod(q) > size and cells are hashed */
    uint32_t cells;                /* prod(q): cells of one tiling when direct */
    uint32_t stride[RLARM_INPUTS]; /* direct-index stride of input i */
    float scale[RLARM_INPUTS];     /* K / width[i]: fine cells per input unit */
} cmac_layout_t;

/* Fill L from the three per-input arrays and the table size; derived fields are set
 * here. Returns CMAC_OK or a CMAC_E_* code (L is then unusable). */
int cmac_layout_init(cmac_layout_t *L, const float lo[RLARM_INPUTS],
                     const float width[RLARM_INPUTS], const uint32_t q[RLARM_INPUTS],
                     uint32_t size);

/* Weights a table of this layout needs: size * RLARM_FUNCS. */
uint32_t cmac_weights(const cmac_layout_t *L);

/* The K cells (tiles) of state x, each < L->size, whatever the values of x. */
void cmac_tiles(const cmac_layout_t *L, const float x[RLARM_INPUTS],
                uint32_t tiles[RLARM_CMAC_K]);

/* The hash of tiling k's elements (see above); unmasked. Defined here, inline, so
 * that the controller's straight-line step inlines it too. */
static RLARM_ALWAYS_INLINE uint32_t cmac_hash(uint32_t k, const uint32_t elem[RLARM_INPUTS])
{
    uint32_t h = 2166136261u;
    h = (h ^ k) * 16777619u;
    RLARM_UNROLL
    for (int i = 0; i < RLARM_INPUTS; i++)
        h = (h ^ elem[i]) * 16777619u;
    /* murmur3's fmix32: every input bit affects every output bit */
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

/* out[f] = sum over the K tiles of w[tile * RLARM_FUNCS + f], for every function f,
 * summed in tiling order 0..K-1 (the controller sums in the same order, so host
 * and target agree bit for bit). */
void cmac_read(const float *w, const uint32_t tiles[RLARM_CMAC_K], float out[RLARM_FUNCS]);

/* Add delta / K to function f's weight in each of the K tiles: the paper's update
 * (p* - p) / |A*| with delta = p* - p (Section 4.1). */
void cmac_add(float *w, const uint32_t tiles[RLARM_CMAC_K], uint32_t f, float delta);

#endif /* RLARM_CMAC_H */
