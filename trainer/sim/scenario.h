/*
 * scenario.h - the task: arm model, time step, joint limits, torque limit,
 * destination and obstacles, and the built-in default (PAPER-NOTES). The
 * consistency checks are in scenario_check.h (they use the arm), the key = value
 * file reader and the hash in io/scenario_file.h.
 */
#ifndef RLARM_SCENARIO_H
#define RLARM_SCENARIO_H

#include "rlarm_config.h"
#include "sim/nlink.h"

#define SCN_MAX_OBSTACLES 8
/* arrive_speed that no arm reaches: success at any speed, the paper's task (rad/s) */
#define SCN_NO_SPEED_LIMIT 1000.0
#define SCN_PI 3.14159265358979323846

typedef enum { ARM_MODEL_PAPER = 0, ARM_MODEL_RIGID = 1, ARM_MODEL_COUNT } arm_model_t;

/* The models' names, indexed by arm_model_t and NULL-terminated: the scenario
 * file's and the options' one list. */
extern const char *const arm_model_name[ARM_MODEL_COUNT + 1];

/* Axis-aligned rectangle [x0, x1] x [y0, y1], metres, x0 < x1, y0 < y1. */
typedef struct {
    double x0, y0, x1, y1;
} scn_rect_t;

typedef struct {
    arm_model_t model;        /* dynamics: paper (eqs. 16-17, gravity sign fixed) or rigid */
    double dt;                /* control interval, s (default 0.02) */
    double substep;           /* RK4 step, s, <= dt, dt a whole multiple (default 0.01) */
    double torque_max;        /* |tau_j| saturation, Nm (default 20); more joints: the
                                 largest of links.tau_max (the actor's mu bound) */
    double th_min[RLARM_JOINTS]; /* lower joint limits, rad (pi/4, -3pi/4[, -3pi/4]) */
    double th_max[RLARM_JOINTS]; /* upper joint limits, rad (7pi/4, 3pi/4[, 3pi/4]) */
    double dest[2];           /* destination D, m (-0.193, 0.395) */
    double tol;               /* reached when |tip - D| < tol, m (0.03) */
    double arrive_speed;      /* ... and |th1dot| + |th2dot| <= this, rad/s (1000: no limit, the paper) */
    double check_step;        /* largest motion of any link point between two collision checks, m (0.01) */
    int max_steps;            /* steps per trial before timeout (100) */
    int n_obstacles;          /* 0..SCN_MAX_OBSTACLES */
    scn_rect_t obs[SCN_MAX_OBSTACLES]; /* obstacles; the default has A, B, C */
#if RLARM_GOAL_INPUTS > 0
    double goal_margin;       /* goal builds: a drawn destination is at least this far from
                                 every obstacle, m (0.05; learn/train.h, trainer_random_dest) */
#endif
    nlink_arm_t links;        /* the arm link by link: builds with more than two joints
                                 simulate it (rigid); the 2-joint build's copy is the
                                 paper's arm, which arm.c has built in */
} scenario_t;

/* The default scenario of PAPER-NOTES; with RLARM_JOINTS = 3 the three-link arm
 * of nlink_three_arm (theta3 limited as theta2, the rigid model) in the same task. */
void scn_default(scenario_t *s);

#endif /* RLARM_SCENARIO_H */
