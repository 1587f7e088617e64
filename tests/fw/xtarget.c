/* xtarget.c - see xtarget.h. Freestanding: it prints through the caller's emit. What it
 * covers: the PCG32 stream, the Gaussian and its logarithm, CMAC tiles (direct and
 * hashed, finite and not), a few hundred learner updates, whose weights it
 * checksums, and the goal inputs' kinematics (goal_sincosf over the arm's range,
 * the quadrant edges, out to and beyond 1e4 rad, non-finite; goal_tip). The reward is left out: it calls libm's expf, which need not agree
 * to the last bit between glibc and newlib (it does not enter the greedy controller). */
#include "xtarget.h"

#include <stdint.h>

#include "rlarm_cmac.h"
#include "rlarm_goal.h"
#include "rlarm_learner.h"
#include "rlarm_prng.h"

#define CELLS 4096u

static float w[CELLS * RLARM_FUNCS];

typedef union {
    float f;
    uint32_t u;
} bits_t;

/* "label" then n words in hex, one line. */
static void emit_words(void (*emit)(const char *), const char *label, const uint32_t *v, int n)
{
    static const char hex[] = "0123456789abcdef";
    char line[160];
    int p = 0;
    while (*label && p < 40)
        line[p++] = *label++;
    for (int i = 0; i < n && p < 150; i++) {
        line[p++] = ' ';
        for (int s = 28; s >= 0; s -= 4)
            line[p++] = hex[(v[i] >> s) & 0xfu];
    }
    line[p++] = '\n';
    line[p] = '\0';
    emit(line);
}

static uint32_t fbits(float f)
{
    bits_t b;
    b.f = f;
    return b.u;
}

static float from_bits(uint32_t u)
{
    bits_t b;
    b.u = u;
    return b.f;
}

static void probe_prng(void (*emit)(const char *))
{
    prng_t g;
    uint32_t v[8];
    prng_seed(&g, 42u, 54u);
    for (int i = 0; i < 8; i++)
        v[i] = prng_u32(&g);
    emit_words(emit, "pcg32", v, 8);
    prng_seed(&g, 7u, 54u);
    for (int r = 0; r < 4; r++) {
        for (int i = 0; i < 8; i++)
            v[i] = fbits(prng_gauss(&g));
        emit_words(emit, "gauss", v, 8);
    }
    static const uint32_t xs[8] = {0x3f800000u, 0x00000001u, 0x00800000u, 0x7f7fffffu,
                                   0x3f3504f3u, 0x3fb504f3u, 0x2edbe6ffu, 0x4b189680u};
    for (int i = 0; i < 8; i++)
        v[i] = fbits(prng_logf(from_bits(xs[i])));
    emit_words(emit, "logf", v, 8);
}

static void probe_tiles(void (*emit)(const char *))
{
    static const float lo[RLARM_INPUTS] = {0.785398185f, -12.0f, -2.35619450f, -12.0f};
    static const float width[RLARM_INPUTS] = {0.5f, 4.0f, 0.5f, 4.0f};
    static const uint32_t q[RLARM_INPUTS] = {12u, 6u, 12u, 6u};
    static const uint32_t xbits[6][RLARM_INPUTS] = {
        {0x40490fdbu, 0x3f000000u, 0x00000000u, 0xbf000000u}, /* pi, 0.5, 0, -0.5 */
        {0x40a00000u, 0x41200000u, 0x3fc00000u, 0xc1200000u}, /* 5, 10, 1.5, -10 */
        {0x7fc00000u, 0x7f800000u, 0xff800000u, 0x00000001u}, /* NaN, inf, -inf, subnormal */
        {0x3f490fdbu, 0xc1400000u, 0xc016cbe4u, 0x41400000u}, /* the box's corners */
        {0x40b00000u, 0x41a00000u, 0x40200000u, 0x7f7fffffu}, /* beyond every range */
        {0x402df854u, 0xbe4ccccdu, 0x3e99999au, 0x40490fdbu}};
    cmac_layout_t direct, hashed;
    (void)cmac_layout_init(&direct, lo, width, q, 20736u);
    (void)cmac_layout_init(&hashed, lo, width, q, CELLS);
    for (int s = 0; s < 6; s++) {
        float x[RLARM_INPUTS];
        uint32_t t[2 * RLARM_CMAC_K];
        for (int i = 0; i < RLARM_INPUTS; i++)
            x[i] = from_bits(xbits[s][i]);
        cmac_tiles(&direct, x, t);
        cmac_tiles(&hashed, x, t + RLARM_CMAC_K);
        emit_words(emit, "tiles", t, 2 * RLARM_CMAC_K);
    }
}

/* FNV-1a over the bits of every weight. */
static uint32_t weights_sum(void)
{
    uint32_t h = 2166136261u;
    for (uint32_t i = 0; i < CELLS * (uint32_t)RLARM_FUNCS; i++)
        h = (h ^ fbits(w[i])) * 16777619u;
    return h;
}

/* A learner fed pseudo-random states and TD errors: every float operation of eqs. 5, 6,
 * 9 and 10 and of the bounds, on a hashed table. */
static void probe_learner(void (*emit)(const char *))
{
    static const float lo[RLARM_INPUTS] = {0.785398185f, -12.0f, -2.35619450f, -12.0f};
    static const float width[RLARM_INPUTS] = {0.5f, 4.0f, 0.5f, 4.0f};
    static const uint32_t q[RLARM_INPUTS] = {12u, 6u, 12u, 6u};
    cmac_layout_t L;
    learner_params_t p;
    static learner_t l;
    prng_t g;
    (void)cmac_layout_init(&L, lo, width, q, CELLS);
    learner_default_params(&p);
    (void)learner_init(&l, &p, w, CELLS, 1);
    prng_seed(&g, 2024u, 54u);
    uint32_t v[4];
    for (int block = 0; block < 4; block++) {
        for (int n = 0; n < 250; n++) {
            float x[RLARM_INPUTS], out[RLARM_FUNCS], next[RLARM_FUNCS];
            float tau[RLARM_JOINTS], e[2 * RLARM_JOINTS];
            uint32_t t[RLARM_CMAC_K], tn[RLARM_CMAC_K];
            for (int i = 0; i < RLARM_INPUTS; i++)
                x[i] = lo[i] + 6.0f * prng_uniform(&g) * (i % 2 ? 4.0f : 0.75f);
            cmac_tiles(&L, x, t);
            cmac_read(w, t, out);
            learner_act(out, &g, tau, e);
            x[0] += 0.1f * tau[0];
            cmac_tiles(&L, x, tn);
            cmac_read(w, tn, next);
            const float r = prng_uniform(&g) < 0.1f ? 60.0f * prng_uniform(&g) - 20.0f : 0.0f;
            const int terminal = r != 0.0f;
            learner_update(&l, t, e, learner_td_error(&l, r, out[0], next[0], terminal));
            if (terminal)
                learner_reset(&l);
        }
        v[block] = weights_sum();
    }
    emit_words(emit, "learner", v, 4);
}

/* The bits of f, every NaN as the one quiet NaN: a NaN's sign and payload are the
 * FPU's (x86 makes 0xffc00000, Arm and RISC-V 0x7fc00000); that it is NaN is the
 * promise (rlarm_goal.h). */
static uint32_t nan_bits(float f)
{
    return f != f ? 0x7fc00000u : fbits(f);
}

static void probe_goal(void (*emit)(const char *))
{
    /* angles: a sweep over [-8, 8] rad, multiples of pi/2 and their float neighbours,
     * large and non-finite arguments (bits) */
    static const uint32_t special[16] = {
        0x3fc90fdbu, 0x3fc90fdau, 0x40490fdbu, 0xc0490fdbu, 0x4096cbe4u, 0x40c90fdbu, 0x461c3c00u,
        0xc61c3c00u, 0x461c4000u, 0x00000000u, 0x80000000u, 0x00000001u, 0x7fc00000u, 0x7f800000u,
        0xff800000u, 0x7f7fffffu};
    uint32_t v[8];
    for (int r = 0; r < 24; r++) {
        for (int i = 0; i < 4; i++) {
            const int n = 4 * r + i;
            const float x = n < 80 ? -8.0f + 0.2037f * (float)n : from_bits(special[n - 80]);
            float sn, cs;
            goal_sincosf(x, &sn, &cs);
            v[2 * i] = nan_bits(sn);
            v[2 * i + 1] = nan_bits(cs);
        }
        emit_words(emit, "sincos", v, 8);
    }
    const goal_geom_t geom = {GOAL_ENC_ERROR, {0.23f, 0.25f}};
    for (int r = 0; r < 4; r++) {
        for (int i = 0; i < 4; i++) {
            const float th[2] = {0.785398163f + 1.23f * (float)(4 * r + i) / 4.0f,
                                 -2.35619449f + 1.17f * (float)(4 * r + i) / 4.0f};
            float tip[2];
            goal_tip(&geom, th, tip);
            v[2 * i] = fbits(tip[0]);
            v[2 * i + 1] = fbits(tip[1]);
        }
        emit_words(emit, "tip", v, 8);
    }
}

void xtarget_probe(void (*emit)(const char *line))
{
    probe_prng(emit);
    probe_tiles(emit);
    probe_learner(emit);
    probe_goal(emit);
}
