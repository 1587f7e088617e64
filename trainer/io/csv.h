/*
 * csv.h - the CSV files of a run: the training log (DIR/log.csv), the evaluation
 * (DIR/eval.csv) and trajectory traces (DIR/trace_<start>.csv). Columns are
 * documented in the README; tools/rlarm_io.py reads them.
 */
#ifndef RLARM_CSV_H
#define RLARM_CSV_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "io/fio.h"
#include "learn/eval.h"
#include "learn/summary.h"
#include "learn/train.h"

/* The header line of log.csv, newline included. */
#define CSV_LOG_HEADER                                                                      \
    "cycle,successes,collisions,timeouts,steps,mean_return,obstacle_hits,limit_hits,"       \
    "speed_penalties,arrival_speed,wall_s\n"

/* Start a new log at path: a file holding the header replaces any old one
 * atomically, then log is opened on it for appending. 0, or -1 with err. */
int csv_log_create(fio_file_t *log, const char *path, char *err, size_t errlen);

/* Append the row of cycle `cycle` (stats st, wall seconds) and flush it; log's crc
 * and bytes then cover the whole file. 0, or -1 with err naming the file and why. */
int csv_log_row(fio_file_t *log, uint32_t cycle, const train_stats_t *st, double wall,
                char *err, size_t errlen);

/* Resume the log at path from a checkpoint of `cycles` cycles whose run record says
 * the log's first `bytes` bytes have CRC-32 `crc`. Every kept row is checked (ends
 * with a newline, no NUL, 11 numeric fields, its cycle number the next one) and a
 * bad one is named by its line; then the kept bytes must be the checkpoint's.
 * Only then are the rows after the checkpoint cut away (atomically) and log opened
 * for appending. 0, or -1 with err. */
int csv_log_resume(const char *path, uint32_t cycles, uint64_t bytes, uint32_t crc,
                   fio_file_t *log, char *err, size_t errlen);

/* Write DIR's eval.csv: one row per start. 0, or -1 with a message in err. */
int csv_eval_write(const char *dir, const eval_start_t *st, const eval_result_t *res, int n,
                   char *err, size_t errlen);

/* Read the training log at path into c[0..max): *n rows. Every row must be
 * complete and its cycle number the next one. 0, or -1 with a message naming the
 * line and column in err. */
int csv_log_read(const char *path, summary_cycle_t *c, int max, int *n, char *err,
                 size_t errlen);

/* The header line of eval.csv, newline included: a theta column per joint. */
#if RLARM_JOINTS == 2
#define CSV_EVAL_THETAS "theta1,theta2,"
#elif RLARM_JOINTS == 3
#define CSV_EVAL_THETAS "theta1,theta2,theta3,"
#else
#error "no eval.csv header for this RLARM_JOINTS (2 or 3)"
#endif
/* Goal builds: each row's destination (and, with a jump, the first one and the step). */
#if RLARM_GOAL_INPUTS > 0
#define CSV_EVAL_GOAL "dest_x,dest_y,first_x,first_y,jump,"
#else
#define CSV_EVAL_GOAL ""
#endif
#define CSV_EVAL_HEADER                                                                     \
    "start," CSV_EVAL_THETAS CSV_EVAL_GOAL "label,outcome,steps,arrival_speed,torque_change\n"

/* Read an eval.csv (as csv_eval_write writes it) into st and res [0..max): *n rows.
 * 0, or -1 with a message naming the line and column in err. */
int csv_eval_read(const char *path, eval_start_t *st, eval_result_t *res, int max, int *n,
                  char *err, size_t errlen);

/* The header line of a trace file, newline included. */
extern const char csv_trace_header[];

/* Where csv_trace_row writes: the file, and the scenario whose arm gives the
 * joint positions. */
typedef struct {
    fio_file_t *file;      /* the trace file (checked writes) */
    const scenario_t *scn; /* the task (its arm) */
} csv_trace_t;

/* An eval_trace_fn: one trace row; ctx is a csv_trace_t. */
void csv_trace_row(void *ctx, int step, double t, const arm_state_t *s,
                   const double tau[RLARM_JOINTS], double v, const char *event);

#endif /* RLARM_CSV_H */
