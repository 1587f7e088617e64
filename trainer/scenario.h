/*
 * scenario.h - the task: arm model, time step, joint limits, torque limit,
 * destination and obstacles. A built-in default (PAPER-NOTES) and a key = value
 * file reader that validates every field.
 */
#ifndef RLARM_SCENARIO_H
#define RLARM_SCENARIO_H

#include <stddef.h>

#define SCN_MAX_OBSTACLES 8
/* arrive_speed that no arm reaches: success at any speed, the paper's task (rad/s) */
#define SCN_NO_SPEED_LIMIT 1000.0

typedef enum { ARM_MODEL_PAPER = 0, ARM_MODEL_RIGID = 1 } arm_model_t;

/* Axis-aligned rectangle [x0, x1] x [y0, y1], metres, x0 < x1, y0 < y1. */
typedef struct {
    double x0, y0, x1, y1;
} scn_rect_t;

typedef struct {
    arm_model_t model;        /* dynamics: paper (eqs. 16-17, gravity sign fixed) or rigid */
    double dt;                /* control interval, s (default 0.02) */
    double substep;           /* RK4 step, s, <= dt, dt a whole multiple (default 0.01) */
    double torque_max;        /* |tau_j| saturation, Nm (default 20) */
    double th_min[2];         /* lower joint limits, rad (pi/4, -3pi/4) */
    double th_max[2];         /* upper joint limits, rad (7pi/4, 3pi/4) */
    double dest[2];           /* destination D, m (-0.193, 0.395) */
    double tol;               /* reached when |tip - D| < tol, m (0.03) */
    double arrive_speed;      /* ... and |th1dot| + |th2dot| <= this, rad/s (1000: no limit, the paper) */
    double check_step;        /* largest motion of any link point between two collision checks, m (0.01) */
    int max_steps;            /* steps per trial before timeout (100) */
    int n_obstacles;          /* 0..SCN_MAX_OBSTACLES */
    scn_rect_t obs[SCN_MAX_OBSTACLES]; /* obstacles; the default has A, B, C */
} scenario_t;

/* The default scenario of PAPER-NOTES. */
void scn_default(scenario_t *s);

/* Read key = value lines from path over a copy of *s (start from scn_default to
 * override only some fields). '#' starts a comment. Keys:
 *   model = paper|rigid       dt = S   substep = S   torque_max = NM   max_steps = N
 *   theta1_min, theta1_max, theta2_min, theta2_max = RAD
 *   dest = X, Y               tol = M   check_step = M   arrive_speed = RAD_PER_S
 *   obstacle = X0, Y0, X1, Y1 (each line adds one; the first obstacle line in a
 *                              file replaces the default obstacles)
 * On error returns -1, leaves *s unchanged and writes one line naming the file,
 * line, field and allowed range into err (size errlen). Returns 0 on success. */
int scn_load(scenario_t *s, const char *path, char *err, size_t errlen);

/* Whole-scenario consistency (substep <= dt, dt/substep whole, obstacles inside the
 * reachable disc, destination reachable, ...). 0, or -1 with a message in err. */
int scn_validate(const scenario_t *s, char *err, size_t errlen);

/* A stable 32-bit hash of every field (CRC-32 of a canonical text form): stored in
 * tables and checkpoints so that a file is only used with the scenario it was made for. */
unsigned long scn_hash(const scenario_t *s);

#endif /* RLARM_SCENARIO_H */
