/*
 * ctab.h - controller descriptors (rlarm_ctrl.h's ctrl_tables_t) built on the host
 * from a trainer's cell-major weight table, as tools/rlarm_export.py writes them
 * into the generated header: float32 columns copied, int16 and int8 columns
 * quantized by ctrl_quantize_i16 and ctrl_quantize_i8. The one host copy of that layout change (the host reference
 * of `rlarm pil`, the tests and the on-line learning checks all use it).
 */
#ifndef RLARM_CTAB_H
#define RLARM_CTAB_H

#include <stdint.h>
#include "rlarm_cmac.h"
#include "rlarm_ctrl.h"

/* Every function in ctab_build's mask. */
#define CTAB_ALL ((1u << RLARM_FUNCS) - 1u)
/* The mu functions only: what the greedy controller needs. */
#define CTAB_MU (((1u << RLARM_JOINTS) - 1u) << RLARM_F_MU(0))

/* A descriptor and the function-major arrays it points to (about 1 MB: static). */
typedef struct {
    ctrl_tables_t tab;                            /* the descriptor */
    float f32[RLARM_FUNCS][RLARM_CMAC_CAPACITY];  /* float32 column of function f */
    int16_t i16[RLARM_FUNCS][RLARM_CMAC_CAPACITY]; /* int16 column of function f */
    int8_t i8[RLARM_FUNCS][RLARM_CMAC_CAPACITY];   /* int8 column of function f */
} ctab_t;

/* Fill t with the descriptor of layout L's weights w (L->size cells of RLARM_FUNCS
 * floats, cell-major), trained at control interval dt (s), in format CTRL_FMT_F32,
 * CTRL_FMT_I16 or CTRL_FMT_I8, holding the functions whose bit (1 << f) is in funcs
 * (the others NULL), and its crc32 as ctrl_init checks it. The weights must be
 * finite. A goal build's descriptor gets its goal geometry from ctab_set_goal. */
void ctab_build(ctab_t *t, const cmac_layout_t *L, const float *w, float dt, uint32_t format,
                uint32_t funcs);

#if RLARM_GOAL_INPUTS > 0
/* Set the descriptor's goal geometry g and its crc32 (which covers it). */
void ctab_set_goal(ctab_t *t, const goal_geom_t *g);
#endif

#endif /* RLARM_CTAB_H */
