/*
 * check_ctrl_props.c - property test of the control step (issue 5): random,
 * extreme and non-finite sensor inputs (NaN of both signs, +/-inf, +/-FLT_MAX,
 * huge, subnormal, +/-0, every limit of the accepted box and one ulp either side
 * of it) on float32, int16 and int8 tables, direct and hashed, sane and corrupted.
 * For every step:
 *   - the flags are exactly what rlarm_ctrl.h specifies: CTRL_FAULT_NONFINITE
 *     (with RANGE) when an input is not finite, CTRL_FAULT_RANGE when a finite one
 *     is outside |x - mid| <= half, CTRL_FAULT_TABLE when a sum is not finite;
 *   - the torques are finite and within +/- torque_max, and 0 on any fault;
 *   - a good step equals the reference: cmac_tiles' cells (all < size), the sum
 *     in tiling order (int16, int8: the integers' int32 sum times the scale),
 *     saturated;
 *   - the fault counter counts the faulted steps.
 * Prints how many inputs it tried ("robust: ...").
 */
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "rlarm_cmac.h"
#include "rlarm_ctrl.h"
#include "rlarm_prng.h"
#include "learn/train.h"

static float mu_f32[2][RLARM_CMAC_CAPACITY];
static int16_t mu_i16[2][RLARM_CMAC_CAPACITY];
static int8_t mu_i8[2][RLARM_CMAC_CAPACITY];
static prng_t g;

/* Tables of layout L: weights uniform in [-a, a] (f32 and its int16 and int8
 * quantizations). */
static void make_tables(const cmac_layout_t *L, float a, ctrl_tables_t *tf, ctrl_tables_t *ti,
                        ctrl_tables_t *t8)
{
    for (int j = 0; j < 2; j++)
        for (uint32_t c = 0; c < L->size; c++)
            mu_f32[j][c] = a * (2.0f * prng_uniform(&g) - 1.0f);
    memset(tf, 0, sizeof *tf);
    tf->version = CTRL_TABLES_VERSION;
    memcpy(tf->lo, L->lo, sizeof tf->lo);
    memcpy(tf->width, L->width, sizeof tf->width);
    memcpy(tf->q, L->q, sizeof tf->q);
    tf->size = L->size;
    tf->hashed = L->hashed;
    tf->dt = 0.02f;
    *ti = *t8 = *tf;
    tf->format = CTRL_FMT_F32;
    ti->format = CTRL_FMT_I16;
    t8->format = CTRL_FMT_I8;
    for (int j = 0; j < 2; j++) {
        tf->f32[RLARM_F_MU(j)] = mu_f32[j];
        ti->i16[RLARM_F_MU(j)] = mu_i16[j];
        ti->scale[RLARM_F_MU(j)] = ctrl_quantize_i16(mu_f32[j], 1, L->size, mu_i16[j]);
        t8->i8[RLARM_F_MU(j)] = mu_i8[j];
        t8->scale[RLARM_F_MU(j)] = ctrl_quantize_i8(mu_f32[j], 1, L->size, mu_i8[j]);
    }
    tf->crc32 = ctrl_tables_crc32(tf);
    ti->crc32 = ctrl_tables_crc32(ti);
    t8->crc32 = ctrl_tables_crc32(t8);
}

/* The special values of input i: the IEEE specials, then the box edges and one
 * ulp either side, then the CMAC's own edges. */
static int specials(const ctrl_instance_t *c, int i, float *v)
{
    int n = 0;
    v[n++] = NAN;
    v[n++] = -NAN;
    v[n++] = INFINITY;
    v[n++] = -INFINITY;
    v[n++] = FLT_MAX;
    v[n++] = -FLT_MAX;
    v[n++] = 1e30f;
    v[n++] = -1e30f;
    v[n++] = 3e9f;
    v[n++] = -3e9f;
    v[n++] = FLT_MIN;
    v[n++] = -FLT_MIN;
    v[n++] = 1.4e-45f; /* the smallest subnormal */
    v[n++] = -1.4e-45f;
    v[n++] = 0.0f;
    v[n++] = -0.0f;
    const float edge[3] = {c->in_lo[i], c->in_hi[i],
                           c->layout.lo[i] + c->layout.width[i] * (float)c->layout.q[i]};
    for (int e = 0; e < 3; e++) {
        v[n++] = edge[e];
        v[n++] = nextafterf(edge[e], INFINITY);
        v[n++] = nextafterf(edge[e], -INFINITY);
    }
    v[n++] = c->layout.lo[i];
    v[n++] = nextafterf(c->layout.lo[i], -INFINITY);
    v[n++] = 0.5f * (c->in_lo[i] + c->in_hi[i]);
    return n;
}

/* The flags rlarm_ctrl.h specifies for input x (before the tables are read). */
static uint32_t want_input_flags(const ctrl_instance_t *c, const float x[RLARM_INPUTS])
{
    uint32_t f = 0;
    for (int i = 0; i < RLARM_INPUTS; i++) {
        if (!isfinite(x[i])) {
            f |= CTRL_FAULT_NONFINITE | CTRL_FAULT_RANGE;
        } else {
            const float mid = 0.5f * (c->in_lo[i] + c->in_hi[i]);
            const float half = 0.5f * (c->in_hi[i] - c->in_lo[i]);
            if (!(fabsf(x[i] - mid) <= half))
                f |= CTRL_FAULT_RANGE;
        }
    }
    return f;
}

typedef struct {
    unsigned steps, good, faults, nonfinite, range, table, edge_accept_outside;
} tally_t;

/* One step of c on x, checked against the reference. */
static void check_step(ctrl_instance_t *c, const ctrl_tables_t *t, const float x[RLARM_INPUTS],
                       tally_t *n)
{
    float tau[RLARM_JOINTS] = {123.0f, -123.0f};
    const uint32_t faults0 = c->faults;
    const uint32_t flags = ctrl_step(c, x, tau);
    const uint32_t want_in = want_input_flags(c, x);
    n->steps++;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        ck_assert_msg(isfinite(tau[j]), "tau not finite");
        ck_assert_msg(fabsf(tau[j]) <= c->lim.torque_max, "tau %g beyond the limit",
                      (double)tau[j]);
    }
    ck_assert_uint_eq(c->last_fault, flags);
    ck_assert_uint_eq(c->faults, faults0 + (flags != 0));
    if (want_in) {
        ck_assert_msg(flags == want_in, "x = (%a, %a, %a, %a): flags %u, want %u", (double)x[0],
                      (double)x[1], (double)x[2], (double)x[3], flags, want_in);
    } else {
        /* the reference: cmac_tiles, the sum in order, saturation */
        uint32_t tiles[RLARM_CMAC_K];
        cmac_tiles(&c->layout, x, tiles);
        float ref[RLARM_JOINTS];
        int bad = 0;
        for (int j = 0; j < RLARM_JOINTS; j++) {
            const int f = RLARM_F_MU(j);
            float acc = 0.0f;
            int32_t sum = 0;
            for (int k = 0; k < RLARM_CMAC_K; k++) {
                ck_assert_uint_lt(tiles[k], c->layout.size);
                if (t->format == CTRL_FMT_F32)
                    acc += t->f32[f][tiles[k]];
                else
                    sum += t->format == CTRL_FMT_I16 ? t->i16[f][tiles[k]] : t->i8[f][tiles[k]];
            }
            if (t->format != CTRL_FMT_F32)
                acc = (float)sum * t->scale[f];
            bad |= !isfinite(acc);
            const float m = c->lim.torque_max;
            ref[j] = acc > m ? m : acc < -m ? -m : acc;
        }
        if (bad) {
            /* rlarm_ctrl.h, step 4: a non-finite mu_j (NaN or an overflowing sum) gives
             * tau = 0 and CTRL_FAULT_TABLE */
            ck_assert_msg(flags == CTRL_FAULT_TABLE, "a non-finite mu: flags %u, want %u", flags,
                          CTRL_FAULT_TABLE);
        } else {
            ck_assert_msg(flags == 0, "x = (%a, %a, %a, %a): flags %u, want 0", (double)x[0],
                          (double)x[1], (double)x[2], (double)x[3], flags);
            for (int j = 0; j < RLARM_JOINTS; j++)
                ck_assert_msg(tau[j] == ref[j], "tau %a, reference %a", (double)tau[j],
                              (double)ref[j]);
        }
        for (int i = 0; i < RLARM_INPUTS; i++)
            n->edge_accept_outside += x[i] < c->in_lo[i] || x[i] > c->in_hi[i];
    }
    if (flags) {
        ck_assert(tau[0] == 0.0f && tau[1] == 0.0f);
        n->faults++;
    } else {
        n->good++;
    }
    n->nonfinite += (flags & CTRL_FAULT_NONFINITE) != 0;
    n->range += (flags & CTRL_FAULT_RANGE) != 0;
    n->table += (flags & CTRL_FAULT_TABLE) != 0;
}

/* Every input at every special value (the others at the centre), every pair of
 * inputs at specials, and random mixes of specials and in-box values. */
static void drive(ctrl_instance_t *c, const ctrl_tables_t *t, tally_t *n, int randoms)
{
    float sp[RLARM_INPUTS][40];
    int ns[RLARM_INPUTS];
    float mid[RLARM_INPUTS];
    for (int i = 0; i < RLARM_INPUTS; i++) {
        ns[i] = specials(c, i, sp[i]);
        mid[i] = 0.5f * (c->in_lo[i] + c->in_hi[i]);
    }
    for (int i = 0; i < RLARM_INPUTS; i++)
        for (int a = 0; a < ns[i]; a++)
            for (int i2 = i; i2 < RLARM_INPUTS; i2++)
                for (int b = 0; b < (i2 == i ? 1 : ns[i2]); b++) {
                    float x[RLARM_INPUTS];
                    memcpy(x, mid, sizeof x);
                    x[i] = sp[i][a];
                    if (i2 != i)
                        x[i2] = sp[i2][b];
                    check_step(c, t, x, n);
                }
    for (int r = 0; r < randoms; r++) {
        float x[RLARM_INPUTS];
        for (int i = 0; i < RLARM_INPUTS; i++) {
            const uint32_t pick = prng_u32(&g) % 8u;
            const float u = prng_uniform(&g);
            if (pick == 0)
                x[i] = sp[i][prng_u32(&g) % (uint32_t)ns[i]];
            else if (pick == 1) /* anywhere within 3 box widths */
                x[i] = c->in_lo[i] + (c->in_hi[i] - c->in_lo[i]) * (7.0f * u - 3.0f);
            else if (pick == 2) { /* any bit pattern at all */
                const uint32_t bits = prng_u32(&g);
                memcpy(&x[i], &bits, sizeof bits);
            } else
                x[i] = c->in_lo[i] + (c->in_hi[i] - c->in_lo[i]) * u;
        }
        check_step(c, t, x, n);
    }
}

static void report(const char *what, const tally_t *n)
{
    printf("robust: ctrl %s: %u steps (%u good, %u faulted: %u non-finite, %u out of range, "
           "%u table); flags, saturation, finiteness and the reference checked on every one\n",
           what, n->steps, n->good, n->faults, n->nonfinite, n->range, n->table);
    if (n->edge_accept_outside)
        printf("robust: ctrl %s: %u accepted inputs lie (by rounding of |x - mid| <= half) "
               "just outside [lo, hi]\n", what, n->edge_accept_outside);
    fflush(stdout);
}

/* Sane tables (large weights: saturation frequent), all four paths. */
START_TEST(random_extreme_inputs)
{
    static const uint32_t sizes[2] = {0, 4096};
    scenario_t scn;
    scn_default(&scn);
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    prng_seed(&g, 2026u, 5u);
    tally_t n;
    memset(&n, 0, sizeof n);
    for (int s = 0; s < 2; s++) {
        preset_t p;
        ck_assert_int_eq(preset_get("case2", &scn, sizes[s], &p), 0);
        ctrl_tables_t tab[3];
        make_tables(&p.layout, 12.0f, &tab[CTRL_FMT_F32], &tab[CTRL_FMT_I16], &tab[CTRL_FMT_I8]);
        for (int fmt = 0; fmt < 3; fmt++) {
            static ctrl_instance_t c;
            ck_assert_int_eq(ctrl_init(&c, &tab[fmt], &lim), CTRL_OK);
            c.super_on = 0u; /* independent readings, not a trajectory */
            drive(&c, &tab[fmt], &n, 25000);
        }
    }
    ck_assert_uint_gt(n.good, 10000u);
    ck_assert_uint_gt(n.nonfinite, 1000u);
    ck_assert_uint_gt(n.range, 1000u);
    report("sane tables, f32, int16 and int8, direct and hashed", &n);
}
END_TEST

/* Corrupted float tables: NaN, +inf, -inf and FLT_MAX cells (whose sums overflow)
 * scattered through them. ctrl_init refuses them (CRC); with the CRC made to
 * match (bad values exported, or flash corrupted after boot: the run-time check
 * is the second line), every step that reads one must fault TABLE. */
START_TEST(corrupted_tables)
{
    scenario_t scn;
    scn_default(&scn);
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    prng_seed(&g, 99u, 1u);
    preset_t p;
    ck_assert_int_eq(preset_get("case2", &scn, 1024, &p), 0);
    ctrl_tables_t tf, ti, t8;
    make_tables(&p.layout, 5.0f, &tf, &ti, &t8);
    static const float poison[4] = {NAN, INFINITY, -INFINITY, FLT_MAX};
    for (uint32_t c = 0; c < p.layout.size; c += 3)
        mu_f32[c % 2][c] = poison[(c / 3) % 4];
    static ctrl_instance_t c;
    ck_assert_int_eq(ctrl_init(&c, &tf, &lim), CTRL_E_CRC);
    tf.crc32 = ctrl_tables_crc32(&tf);
    ck_assert_int_eq(ctrl_init(&c, &tf, &lim), CTRL_OK);
    c.super_on = 0u; /* independent readings, not a trajectory */
    tally_t n;
    memset(&n, 0, sizeof n);
    drive(&c, &tf, &n, 20000);
    ck_assert_uint_gt(n.table, 1000u);
    report("corrupted float tables (NaN, inf, overflowing sums)", &n);
}
END_TEST

Suite *ctrl_props_suite(void)
{
    Suite *s = suite_create("ctrl_props");
    TCase *t = tcase_create("props");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, random_extreme_inputs);
    tcase_add_test(t, corrupted_tables);
    suite_add_tcase(s, t);
    return s;
}
