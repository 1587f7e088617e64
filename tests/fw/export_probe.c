/* export_probe.c - host probe of a generated tables header (tools/fw_check.py):
 * prints the descriptor and every table value, then, for each state read from
 * stdin (four hex float words per line), the controller's torques and flags. */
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
        }
    }
    ctrl_instance_t c;
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    const int rc = ctrl_init(&c, t, &lim);
    if (rc != CTRL_OK) {
        printf("init failed %d\n", rc);
        return 1;
    }
    c.super_on = 0u; /* independent readings, not a trajectory: the per-reading checks */
    unsigned u[4];
    while (scanf("%x %x %x %x", &u[0], &u[1], &u[2], &u[3]) == 4) {
        float x[4], tau[2];
        for (int i = 0; i < 4; i++)
            memcpy(&x[i], &u[i], sizeof x[i]);
        const unsigned fl = (unsigned)ctrl_step(&c, x, tau);
        printf("tau %08x %08x %x\n", bits(tau[0]), bits(tau[1]), fl);
    }
    return 0;
}
