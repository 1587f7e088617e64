/*
 * tables.h - the trained-tables file and the training checkpoint: one binary
 * format, all fields little-endian, floats IEEE 754 binary32.
 *
 *   offset  size         field
 *   0       8            magic "RLARMTB\0"
 *   8       4  u32       format version (TBL_VERSION)
 *   12      4  u32       kind: 0 tables, 1 checkpoint
 *   16      4  u32       joints J (2)
 *   20      4  u32       K, quantizing functions
 *   24      4  u32       functions per cell F = 1 + 2J (V, mu_1..mu_J, sigma_1..sigma_J)
 *   28      4  u32       size: cells in the table
 *   32      4  u32       hashed (0 direct, 1 hashed)
 *   36      4N f32       lo[N]      N = 2J inputs: th1, th1dot, th2, th2dot
 *   ..      4N f32       width[N]
 *   ..      4N u32       q[N]
 *   ..      16 char      preset name, NUL padded ("case1", "case2", ...)
 *   ..      4  u32       scenario hash (scn_hash)
 *   ..      4  u32       model (0 paper, 1 rigid)
 *   ..      4  f32       dt, s
 *   ..      4  f32       torque_max, Nm
 *   ..      4x8 f32      alpha, beta, lambda, gamma, sigma_init, sigma_min, sigma_max, mu_max
 *   ..      4  u32       queue_len
 *   ..      8  u64       seed
 *   ..      4  u32       cycles trained
 *   ..      8  u64       PRNG state   } the generator as it stands after the last
 *   ..      8  u64       PRNG inc     } cycle: a checkpoint resumes from it
 *   ..      4  f32       PRNG spare   }
 *   ..      4  u32       PRNG has_spare }
 *   ..      4*size*F f32 weights, cell-major: w[cell * F + f]
 *   checkpoints only, the run record (what ties the checkpoint to its run folder):
 *   ..      4  u32       trials per cycle
 *   ..      4  u32       CRC-32 of the first log_bytes bytes of DIR/log.csv
 *   ..      8  u64       log_bytes: the log's header and its first `cycles` rows
 *   end-4   4  u32       CRC-32 (IEEE 802.3, zlib's crc32) of every byte before it
 *
 * The loader also checks every weight against the bounds the file records: each
 * mu weight within [-mu_max/K, mu_max/K], each sigma weight within
 * [sigma_min/K, sigma_max/K] (the learner's clipping, rlarm_learner.h).
 */
#ifndef RLARM_TABLES_H
#define RLARM_TABLES_H

#include <stddef.h>
#include <stdint.h>
#include "rlarm_cmac.h"
#include "rlarm_learner.h"
#include "rlarm_prng.h"
#include "sim/scenario.h"

#define TBL_MAGIC "RLARMTB"
#define TBL_VERSION 1u
#define TBL_KIND_TABLES 0u
#define TBL_KIND_CHECKPOINT 1u
#define TBL_MAX_TRIALS 1000000u /* trials per cycle a run record may hold */

/* A checkpoint's run record (all zero in a tables file). */
typedef struct {
    uint32_t trials;    /* trials per cycle */
    uint32_t log_crc;   /* CRC-32 of the log's first log_bytes bytes */
    uint64_t log_bytes; /* the log's header and first `cycles` rows, bytes */
} tbl_run_t;

/* Everything a tables file or checkpoint holds but the weights. */
typedef struct {
    uint32_t kind;                 /* TBL_KIND_* */
    cmac_layout_t layout;          /* the CMAC the weights were made for */
    char preset[16];               /* preset name, NUL terminated */
    uint32_t scenario_hash;        /* scn_hash of the training scenario */
    uint32_t model;                /* arm_model_t */
    float dt;                      /* control interval, s */
    float torque_max;              /* Nm */
    learner_params_t params;       /* learning constants */
    uint64_t seed;                 /* training seed */
    uint32_t cycles;               /* cycles trained */
    prng_t prng;                   /* generator after the last cycle */
    tbl_run_t run;                 /* checkpoint only: the run it belongs to */
} tbl_meta_t;

/* Write meta and the weights w (layout.size * RLARM_FUNCS floats) to path atomically:
 * a temporary file in the same folder, flushed and fsync'ed, then renamed over path.
 * Non-finite weights (a diverged learner) are refused: nothing is written.
 * 0, or -1 with a message in err. */
int tbl_save(const char *path, const tbl_meta_t *meta, const float *w, char *err, size_t errlen);

/* Read path into meta and w (room for cap floats). Checks magic, version, joints,
 * K, functions, the layout, sizes and the CRC before anything is used; a
 * truncated, corrupted, wrong-version or wrong-layout file is an error, never a
 * partial load (w is written only after every check passed). A file longer than the
 * largest this build can load is refused without reading it all. 0, or -1 with a message. */
int tbl_load(const char *path, tbl_meta_t *meta, float *w, size_t cap, char *err, size_t errlen);

/* tbl_load on the len bytes at data (a whole file in memory; name is what the
 * messages call it). The same checks, in the same order, plus: every weight is
 * finite (checked before any is copied), dt and torque_max finite and > 0. */
int tbl_parse(const void *data, size_t len, const char *name, tbl_meta_t *meta, float *w,
              size_t cap, char *err, size_t errlen);

/* Open trained tables for use: the scenario (scn_default, or the file scn_path when
 * not NULL) takes the tables' model and must be the scenario they were trained for
 * (scn_hash). 0, or -1 with a message in err. */
int tbl_open(const char *tables, const char *scn_path, scenario_t *scn, tbl_meta_t *meta,
             float *w, size_t cap, char *err, size_t errlen);

#endif /* RLARM_TABLES_H */
