/*
 * pil_learn.h - `rlarm pil --learn N`: the on-line learning controller
 * (ctrl_learn_step, the core agent) in closed loop with the host arm.
 *
 * The controller starts from the tables (every function, float32: what the learn
 * image compiles in), with the default limits, the default learning constants
 * (mu bounded by the torque limit) and the noise seeded CTRL_LEARN_SEED, as the
 * learn image does. It learns over N trials of the trainer's loop
 * (trainer_episode) from random starts (seed, EVAL_PRNG_STREAM) on scenario scn,
 * which may differ from the one the tables were trained on (adaptation: a moved
 * destination, a heavier arm). Every `block` trials it prints the outcomes.
 *
 * With an image (a learn build, under qemu) the same states, rewards and end codes
 * go to the image at every step: torques and flags must be bit-equal at every
 * step, and at the end the CRC-32 of the image's RAM weights must equal the
 * host's. Any difference fails (exit 1).
 */
#ifndef RLARM_PIL_LEARN_H
#define RLARM_PIL_LEARN_H

#include "io/pil_link.h"
#include "io/tables.h"
#include "sim/scenario.h"

typedef struct {
    const char *cmd;          /* command name for messages */
    const char *tables;       /* path of the start tables (checked against the banner) */
    const tbl_meta_t *meta;   /* their header */
    const float *w;           /* their weights, cell-major */
    const scenario_t *scn;    /* the arm the controller learns on */
    int trials;               /* trials of on-line learning */
    int block;                /* trials per printed line */
    unsigned long seed;       /* of the random starts */
    const char *elf;          /* a learn image, or NULL for the host alone */
    const char *qemu;         /* qemu-system-arm */
    int machine;              /* index in pil_machines */
} pil_learn_t;

/* Run it; 0 when every check passed, 1 on a mismatch, another code on a failed link. */
int pil_learn(const pil_learn_t *o);

/* One line on stderr for a step whose words differ, "rlarm CMD: WHERE: host w...,
 * firmware w... (torques, then flags)". */
void pil_mismatch_print(const char *cmd, const char *where, const uint32_t host[PIL_WORDS],
                        const uint32_t fw[PIL_WORDS]);

#endif /* RLARM_PIL_LEARN_H */
