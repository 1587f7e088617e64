/*
 * tables.h - the trained-tables file and the training checkpoint: one binary
 * format, all fields little-endian, floats IEEE 754 binary32.
 *
 *   the header      TBL_HEADER_FIELDS below, in that order, nothing between them
 *                   (TBL_HEADER_BYTES = 188 bytes for J = 2)
 *   the weights     4*size*F bytes, f32, cell-major: w[cell * F + f]
 *   the run record  checkpoints only: TBL_RUN_FIELDS below (TBL_RUN_BYTES = 16), what
 *                   ties the checkpoint to its run folder
 *   the CRC         u32, CRC-32 (IEEE 802.3, zlib's crc32) of every byte before it
 *
 * The field lists are the one description of the file: the writer, the reader,
 * the sizes and `rlarm tables-format` (the JSON that tools/rlarm_tables.py reads,
 * kept as tools/tables_format.json and checked by make check) derive from them.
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
#include "rlarm_goal.h"
#include "rlarm_learner.h"
#include "rlarm_prng.h"
#include "sim/scenario.h"

#define TBL_MAGIC "RLARMTB"
#define TBL_VERSION 1u
#define TBL_KIND_TABLES 0u
#define TBL_KIND_CHECKPOINT 1u
#define TBL_MAX_TRIALS 1000000u /* trials per cycle a run record may hold */

/* The header, X(name, type, count, what) per field in file order; type U32, U64
 * or F32 (count numbers) or CHR (count bytes). N = RLARM_INPUTS = 2J inputs
 * (th1, th1dot, th2, th2dot), and in goal builds the two goal inputs after them;
 * goal builds (build/rlarm-goal) end the header with TBL_GOAL_FIELDS, so that the
 * other builds' files stay as they were. */
#define TBL_HEADER_FIELDS(X)                                                               \
    X(magic, CHR, 8, "\"RLARMTB\" and a NUL (TBL_MAGIC)")                                   \
    X(version, U32, 1, "format version (TBL_VERSION)")                                       \
    X(kind, U32, 1, "0 tables, 1 checkpoint")                                                \
    X(joints, U32, 1, "joints J")                                                            \
    X(k, U32, 1, "K, quantizing functions")                                                  \
    X(funcs, U32, 1, "functions per cell F = 1 + 2J (V, mu_1..mu_J, sigma_1..sigma_J)")     \
    X(size, U32, 1, "cells in the table")                                                    \
    X(hashed, U32, 1, "0 direct, 1 hashed")                                                  \
    X(lo, F32, RLARM_INPUTS, "lower end of each input's range")                              \
    X(width, F32, RLARM_INPUTS, "width of each input's quantization cell")                   \
    X(q, U32, RLARM_INPUTS, "elements per input (Q)")                                        \
    X(preset, CHR, 16, "preset name, NUL padded (case1, case2, ...)")                        \
    X(scenario_hash, U32, 1, "scn_hash of the training scenario")                            \
    X(model, U32, 1, "0 paper, 1 rigid")                                                     \
    X(dt, F32, 1, "control interval, s")                                                     \
    X(torque_max, F32, 1, "torque saturation, Nm")                                           \
    X(alpha, F32, 1, "learning rate of V")                                                   \
    X(beta, F32, 1, "learning rate of mu and sigma")                                         \
    X(lambda, F32, 1, "eligibility decay")                                                   \
    X(gamma, F32, 1, "discount")                                                             \
    X(sigma_init, F32, 1, "initial sigma, Nm")                                               \
    X(sigma_min, F32, 1, "sigma floor, Nm")                                                  \
    X(sigma_max, F32, 1, "sigma ceiling, Nm")                                                \
    X(mu_max, F32, 1, "|mu| bound, Nm")                                                      \
    X(queue_len, U32, 1, "visits kept for the eligibility trace")                            \
    X(seed, U64, 1, "training seed")                                                         \
    X(cycles, U32, 1, "cycles trained")                                                      \
    X(prng_state, U64, 1, "PRNG state after the last cycle: a checkpoint resumes from it")   \
    X(prng_inc, U64, 1, "PRNG increment")                                                    \
    X(prng_spare, F32, 1, "PRNG spare Gaussian")                                             \
    X(prng_has_spare, U32, 1, "PRNG has_spare")                                             \
    TBL_GOAL_FIELDS(X)

/* How the goal inputs are made (rlarm_goal.h's goal_geom_t): goal builds only. */
#if RLARM_GOAL_INPUTS > 0
#define TBL_GOAL_FIELDS(X)                                                                 \
    X(goal_enc, U32, 1, "goal inputs: 0 the error D - tip, 1 the destination D")           \
    X(goal_link, F32, RLARM_JOINTS, "link lengths of the goal inputs' kinematics, m")
#else
#define TBL_GOAL_FIELDS(X)
#endif

#define TBL_CTYPE_U32 uint32_t
#define TBL_CTYPE_U64 uint64_t
#define TBL_CTYPE_F32 float
#define TBL_CTYPE_CHR char
#define TBL_BYTES_U32 4
#define TBL_BYTES_U64 8
#define TBL_BYTES_F32 4
#define TBL_BYTES_CHR 1

/* The header as it stands in the file, field for field. */
#define TBL_DECLARE_(name, type, count, what) TBL_CTYPE_##type name[count];
typedef struct {
    TBL_HEADER_FIELDS(TBL_DECLARE_)
} tbl_header_t;
#undef TBL_DECLARE_

/* Bytes of the header (everything before the weights). */
#define TBL_FIELD_BYTES_(name, type, count, what) +(count) * TBL_BYTES_##type
#define TBL_HEADER_BYTES (0 TBL_HEADER_FIELDS(TBL_FIELD_BYTES_))

/* A checkpoint's run record, after the weights, X(...) as above; every field is one
 * number (count 1). */
#define TBL_RUN_FIELDS(X)                                                                   \
    X(trials, U32, 1, "trials per cycle")                                                   \
    X(log_crc, U32, 1, "CRC-32 of the first log_bytes bytes of DIR/log.csv")                \
    X(log_bytes, U64, 1, "the log's header and its first `cycles` rows, bytes")

/* The run record (all zero in a tables file). */
#define TBL_RUN_DECLARE_(name, type, count, what) TBL_CTYPE_##type name;
typedef struct {
    TBL_RUN_FIELDS(TBL_RUN_DECLARE_)
} tbl_run_t;
#undef TBL_RUN_DECLARE_

/* Bytes of the run record. */
#define TBL_RUN_BYTES (0 TBL_RUN_FIELDS(TBL_FIELD_BYTES_))

/* One field of the header, for describing the format (`rlarm tables-format`). */
typedef struct {
    const char *name;  /* as in TBL_HEADER_FIELDS */
    const char *type;  /* "u32", "u64", "f32" or "chr" */
    unsigned count;    /* numbers (or bytes, chr) */
    unsigned bytes;    /* bytes of one */
    const char *what;  /* its meaning */
} tbl_field_t;

/* The header's fields in file order. */
extern const tbl_field_t tbl_fields[];
extern const unsigned tbl_n_fields;
/* The run record's fields in file order. */
extern const tbl_field_t tbl_run_fields[];
extern const unsigned tbl_n_run_fields;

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
    goal_geom_t goal;              /* the goal inputs (goal builds; zero elsewhere) */
    tbl_run_t run;                 /* checkpoint only: the run it belongs to */
} tbl_meta_t;

/* Status of the functions below: 0, or the first thing found wrong. */
typedef enum {
    TBL_OK = 0,
    TBL_E_IO = -1,       /* cannot open, read, write or rename the file */
    TBL_E_NOMEM = -2,    /* out of memory */
    TBL_E_FORMAT = -3,   /* not a tables file of this version, or truncated */
    TBL_E_CRC = -4,      /* CRC-32 mismatch: corrupted */
    TBL_E_LAYOUT = -5,   /* joints, K, functions, CMAC layout or size not this build's */
    TBL_E_VALUE = -6,    /* a weight or header number out of range (NaN, infinite, ...) */
    TBL_E_SCENARIO = -7  /* tbl_open: the scenario file is bad or not the tables' */
} tbl_status_t;

/* The name and meaning of a status ("TBL_E_CRC (...)"). */
const char *tbl_strerror(int status);

/* Write meta and the weights w (layout.size * RLARM_FUNCS floats) to path atomically:
 * a temporary file in the same folder, flushed and fsync'ed, then renamed over path.
 * Non-finite weights (a diverged learner) are refused: nothing is written.
 * 0, or a TBL_E_* status with a message in err. */
int tbl_save(const char *path, const tbl_meta_t *meta, const float *w, char *err, size_t errlen);

/* Read path into meta and w (room for cap floats). Checks magic, version, joints,
 * K, functions, the layout, sizes and the CRC before anything is used; a
 * truncated, corrupted, wrong-version or wrong-layout file is an error, never a
 * partial load (w is written only after every check passed). A file longer than the
 * largest this build can load is refused without reading it all. 0, or a TBL_E_* status
 * with a message. */
int tbl_load(const char *path, tbl_meta_t *meta, float *w, size_t cap, char *err, size_t errlen);

/* tbl_load on the len bytes at data (a whole file in memory; name is what the
 * messages call it). The same checks, in the same order, plus: every weight is
 * finite (checked before any is copied), dt and torque_max finite and > 0. */
int tbl_parse(const void *data, size_t len, const char *name, tbl_meta_t *meta, float *w,
              size_t cap, char *err, size_t errlen);

/* Open trained tables for use: the scenario (scn_default, or the file scn_path when
 * not NULL) takes the tables' model and must be the scenario they were trained for
 * (scn_hash). 0, or a TBL_E_* status with a message in err. */
int tbl_open(const char *tables, const char *scn_path, scenario_t *scn, tbl_meta_t *meta,
             float *w, size_t cap, char *err, size_t errlen);

#endif /* RLARM_TABLES_H */
