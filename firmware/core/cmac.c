/* cmac.c - CMAC tile coding (see rlarm_cmac.h for the exact quantization and hash). */
#include "rlarm_cmac.h"

#include <math.h>

int cmac_layout_init(cmac_layout_t *L, const float lo[RLARM_INPUTS],
                     const float width[RLARM_INPUTS], const uint32_t q[RLARM_INPUTS],
                     uint32_t size)
{
    uint64_t cells = 1;
    cmac_layout_t t;
    for (int i = 0; i < RLARM_INPUTS; i++) {
        if (q[i] == 0 || q[i] > 65535u)
            return CMAC_E_Q;
        /* A width must be positive and finite, so the scale K/width is too. */
        if (!(width[i] > 0.0f) || !isfinite(width[i]) || !isfinite(lo[i]) ||
            !isfinite((float)RLARM_CMAC_K / width[i]))
            return CMAC_E_WIDTH;
        t.lo[i] = lo[i];
        t.width[i] = width[i];
        t.q[i] = q[i];
        t.scale[i] = (float)RLARM_CMAC_K / width[i];
        t.stride[i] = (uint32_t)(cells <= UINT32_MAX ? cells : 0);
        cells *= q[i];
        if (cells > (uint64_t)UINT32_MAX)
            cells = (uint64_t)UINT32_MAX + 1u; /* saturate: it can only be hashed */
    }
    if (size == 0 || size > RLARM_CMAC_CAPACITY)
        return CMAC_E_SIZE;
    t.hashed = cells * RLARM_CMAC_K > size;
    if (t.hashed && (size & (size - 1u)) != 0)
        return CMAC_E_SIZE;
    t.cells = (uint32_t)(cells <= UINT32_MAX ? cells : 0);
    t.size = size;
    *L = t;
    return CMAC_OK;
}

uint32_t cmac_weights(const cmac_layout_t *L)
{
    return L->size * (uint32_t)RLARM_FUNCS;
}

/* Fine cell of x on input i, clamped to [0, K*q - 1]; the comparison form also
 * sends NaN to 0, since every comparison with NaN is false. */
static uint32_t fine_cell(const cmac_layout_t *L, int i, float x)
{
    const float u = (x - L->lo[i]) * L->scale[i];
    const uint32_t top = L->q[i] * (uint32_t)RLARM_CMAC_K - 1u;
    /* selects, not branches, so that the inputs go through in vector lanes: u
     * below 1 truncates to 0 as the 0 it is replaced by, and top (< 2^18) is exact
     * in a float */
    const float lo = u >= 1.0f ? u : 0.0f;
    return (uint32_t)(lo < (float)top ? lo : (float)top);
}

void cmac_tiles(const cmac_layout_t *L, const float x[RLARM_INPUTS],
                uint32_t tiles[RLARM_CMAC_K])
{
    const uint32_t K = (uint32_t)RLARM_CMAC_K;
    uint32_t fine[RLARM_INPUTS];
    for (int i = 0; i < RLARM_INPUTS; i++)
        fine[i] = fine_cell(L, i, x[i]);
    if (!L->hashed) {
        /* fine = K b + r (r < K) gives element (fine + k) / K = b + [k >= K - r] of
         * tiling k < K, and b <= q - 1 (fine <= K q - 1): the clamp to q - 1 only
         * stops the step at b = q - 1. So tiling 0's cell plus, per input, its
         * stride from tiling K - r on: the cells of rlarm_cmac.h's definition. */
        uint32_t cell = 0, from[RLARM_INPUTS], step[RLARM_INPUTS];
        for (int i = 0; i < RLARM_INPUTS; i++) {
            const uint32_t b = fine[i] / K;
            cell += b * L->stride[i];
            from[i] = K - fine[i] % K;
            step[i] = b + 1u < L->q[i] ? L->stride[i] : 0u;
        }
        for (uint32_t k = 0; k < K; k++) {
            uint32_t c = k * L->cells + cell;
            for (int i = 0; i < RLARM_INPUTS; i++)
                c += k >= from[i] ? step[i] : 0u;
            tiles[k] = c;
        }
        return;
    }
    for (uint32_t k = 0; k < K; k++) {
        uint32_t elem[RLARM_INPUTS];
        for (int i = 0; i < RLARM_INPUTS; i++) {
            uint32_t e = (fine[i] + k) / K;
            elem[i] = e < L->q[i] ? e : L->q[i] - 1u;
        }
        tiles[k] = cmac_hash(k, elem) & (L->size - 1u);
    }
}

/* The sums are kept in locals, not in out: out could alias w as far as the compiler
 * knows, so summing into it would take every partial sum through memory. V apart and
 * the 2J actor weights as one loop over lanes (as learner_update): one vector add
 * per cell. RLARM_FUNCS = 1 + 2J, V first (rlarm_config.h). */
void cmac_read(const float *w, const uint32_t tiles[RLARM_CMAC_K], float out[RLARM_FUNCS])
{
    float v = 0.0f, actor[2 * RLARM_JOINTS];
    for (int i = 0; i < 2 * RLARM_JOINTS; i++)
        actor[i] = 0.0f;
    for (int k = 0; k < RLARM_CMAC_K; k++) {
        const float *cell = w + (uint32_t)tiles[k] * (uint32_t)RLARM_FUNCS;
        v += cell[RLARM_F_V];
        for (int i = 0; i < 2 * RLARM_JOINTS; i++)
            actor[i] += cell[RLARM_F_MU(0) + i];
    }
    out[RLARM_F_V] = v;
    for (int i = 0; i < 2 * RLARM_JOINTS; i++)
        out[RLARM_F_MU(0) + i] = actor[i];
}

void cmac_add(float *w, const uint32_t tiles[RLARM_CMAC_K], uint32_t f, float delta)
{
    const float d = delta / (float)RLARM_CMAC_K;
    for (int k = 0; k < RLARM_CMAC_K; k++)
        w[tiles[k] * (uint32_t)RLARM_FUNCS + f] += d;
}
