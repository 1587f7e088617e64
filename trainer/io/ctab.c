/* ctab.c - controller descriptors from cell-major weights (see ctab.h). */
#include "io/ctab.h"

#include <string.h>

void ctab_build(ctab_t *t, const cmac_layout_t *L, const float *w, float dt, uint32_t format,
                uint32_t funcs)
{
    ctrl_tables_t *tab = &t->tab;
    memset(tab, 0, sizeof *tab);
    tab->version = CTRL_TABLES_VERSION;
    memcpy(tab->lo, L->lo, sizeof tab->lo);
    memcpy(tab->width, L->width, sizeof tab->width);
    memcpy(tab->q, L->q, sizeof tab->q);
    tab->size = L->size;
    tab->hashed = L->hashed;
    tab->format = format;
    tab->dt = dt;
    for (uint32_t f = 0; f < RLARM_FUNCS; f++) {
        if (!(funcs & (1u << f)))
            continue;
        if (format == CTRL_FMT_I16) {
            tab->scale[f] = ctrl_quantize_i16(w + f, RLARM_FUNCS, L->size, t->i16[f]);
            tab->i16[f] = t->i16[f];
        } else if (format == CTRL_FMT_I8) {
            tab->scale[f] = ctrl_quantize_i8(w + f, RLARM_FUNCS, L->size, t->i8[f]);
            tab->i8[f] = t->i8[f];
        } else {
            for (uint32_t cell = 0; cell < L->size; cell++)
                t->f32[f][cell] = w[cell * RLARM_FUNCS + f];
            tab->f32[f] = t->f32[f];
        }
    }
    tab->crc32 = ctrl_tables_crc32(tab);
}

#if RLARM_GOAL_INPUTS > 0
void ctab_set_goal(ctab_t *t, const goal_geom_t *g)
{
    t->tab.goal = *g;
    t->tab.crc32 = ctrl_tables_crc32(&t->tab);
}
#endif
