/* export_probe.c - host probe of a generated tables header (tools/fw_check.py):
 * prints the descriptor and every table value, then, for each state read from
 * stdin (four hex float words per line; goal builds: and the destination's two),
 * the controller's torques and flags (goal builds: and goal_inputs' two).
 * Built with -DRLARM_CTRL_FIXED=1 (ctrl.c then takes the header's layout as
 * constants, as on the MCU) it first prints ctrl_init's status for copies of the
 * descriptor with one field of the layout or the format changed: each must be
 * refused. */
#include <stdio.h>
#include <string.h>

#include "rlarm_ctrl.h"
#include "rlarm_tables_gen.h"

static unsigned bits(float f)
{
    unsigned u;
    memcpy(&u, &f, sizeof u);
    return u;
}

int main(void)
{
    const ctrl_tables_t *t = &rlarm_tables;
    printf("layout %u %u %u %08x %08x %08x %u %08x\n", (unsigned)t->size, (unsigned)t->hashed,
           (unsigned)t->format, (unsigned)RLARM_TABLES_LAYOUT_ID, (unsigned)RLARM_TABLES_SRC_CRC32,
           (unsigned)t->crc32, (unsigned)RLARM_TABLES_DT_US, bits(t->dt));
    for (int f = 0; f < RLARM_FUNCS; f++) {
        if (t->format == CTRL_FMT_F32 && t->f32[f]) {
            printf("f32 %d", f);
            for (uint32_t c = 0; c < t->size; c++)
                printf(" %08x", bits(t->f32[f][c]));
            putchar('\n');
        } else if (t->format == CTRL_FMT_I16 && t->i16[f]) {
            printf("i16 %d %08x", f, bits(t->scale[f]));
            for (uint32_t c = 0; c < t->size; c++)
                printf(" %d", t->i16[f][c]);
            putchar('\n');
        } else if (t->format == CTRL_FMT_I8 && t->i8[f]) {
            printf("i8 %d %08x", f, bits(t->scale[f]));
            for (uint32_t c = 0; c < t->size; c++)
                printf(" %d", t->i8[f][c]);
            putchar('\n');
        }
    }
    ctrl_instance_t c;
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
#if RLARM_CTRL_FIXED
    {
        ctrl_tables_t m[5];
        for (int n = 0; n < 5; n++)
            m[n] = *t;
        m[0].lo[1] = m[0].lo[1] + 0.25f;
        m[1].width[2] = m[1].width[2] * 2.0f;
        m[2].q[3] = m[2].q[3] - 1u;
        m[2].size = t->hashed ? t->size : t->size / t->q[3] * (t->q[3] - 1u);
        m[3].size = 1024u; /* hashed into fewer cells */
        m[3].hashed = 1u;
        /* the other format, with its pointers and scales in place */
        m[4].format = t->format == CTRL_FMT_F32 ? CTRL_FMT_I16 : CTRL_FMT_F32;
        for (int f = 0; f < RLARM_FUNCS; f++) {
            const void *a = t->f32[f] ? (const void *)t->f32[f]
                            : t->i16[f] ? (const void *)t->i16[f] : (const void *)t->i8[f];
            m[4].f32[f] = a;
            m[4].i16[f] = a;
            m[4].i8[f] = a;
            m[4].scale[f] = 1.0f;
        }
        printf("refused");
        for (int n = 0; n < 5; n++)
            printf(" %d", ctrl_init(&c, &m[n], &lim));
        putchar('\n');
    }
#endif
    const int rc = ctrl_init(&c, t, &lim);
    if (rc != CTRL_OK) {
        printf("init failed %d\n", rc);
        return 1;
    }
    c.super_on = 0u; /* independent readings, not a trajectory: the per-reading checks */
    unsigned u[6];
#if RLARM_GOAL_INPUTS > 0
    /* goal builds: the destination follows the four readings; the line also gives the
     * goal inputs goal_inputs makes of them (the trainer's), for numpy's CMAC read */
    while (scanf("%x %x %x %x %x %x", &u[0], &u[1], &u[2], &u[3], &u[4], &u[5]) == 6) {
        float x[RLARM_INPUTS], d[2], tau[2];
        for (int i = 0; i < 4; i++)
            memcpy(&x[i], &u[i], sizeof x[i]);
        memcpy(&d[0], &u[4], sizeof d[0]);
        memcpy(&d[1], &u[5], sizeof d[1]);
        if (ctrl_set_dest(&c, d) != CTRL_OK) {
            printf("dest refused\n");
            continue;
        }
        const unsigned fl = (unsigned)ctrl_step(&c, x, tau);
        goal_inputs(&t->goal, d, x);
        printf("tau %08x %08x %x %08x %08x\n", bits(tau[0]), bits(tau[1]), fl, bits(x[4]), bits(x[5]));
    }
#else
    while (scanf("%x %x %x %x", &u[0], &u[1], &u[2], &u[3]) == 4) {
        float x[4], tau[2];
        for (int i = 0; i < 4; i++)
            memcpy(&x[i], &u[i], sizeof x[i]);
        const unsigned fl = (unsigned)ctrl_step(&c, x, tau);
        printf("tau %08x %08x %x\n", bits(tau[0]), bits(tau[1]), fl);
    }
#endif
    return 0;
}
