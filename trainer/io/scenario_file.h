/*
 * scenario_file.h - the scenario file (key = value lines, every field validated)
 * and the scenario hash that tables and checkpoints store.
 */
#ifndef RLARM_SCENARIO_FILE_H
#define RLARM_SCENARIO_FILE_H

#include <stddef.h>
#include "sim/scenario.h"

/* Read key = value lines from path over a copy of *s (start from scn_default to
 * override only some fields). '#' starts a comment. Keys:
 *   model = paper|rigid       dt = S   substep = S   torque_max = NM   max_steps = N
 *   theta1_min, theta1_max, theta2_min, theta2_max = RAD
 *   dest = X, Y               tol = M   check_step = M   arrive_speed = RAD_PER_S
 *   obstacle = X0, Y0, X1, Y1 (each line adds one; the first obstacle line in a
 *                              file replaces the default obstacles)
 * The reader fills a copy and validates every value as it is read (type and
 * range), then the whole copy (scn_check); *s is written only when all passed.
 * On error returns -1, leaves *s unchanged and writes one line naming the file,
 * line, field and allowed range into err (size errlen). Returns 0 on success. */
int scn_load(scenario_t *s, const char *path, char *err, size_t errlen);

/* The scenario a command runs on: scn_default, then the file path over it when path
 * is not NULL (scn_load). 0, or -1 with the message in err. */
int scn_open(scenario_t *s, const char *path, char *err, size_t errlen);

/* A stable 32-bit hash of every field (CRC-32 of a canonical text form): stored in
 * tables and checkpoints so that a file is only used with the scenario it was made for. */
unsigned long scn_hash(const scenario_t *s);

#endif /* RLARM_SCENARIO_FILE_H */
