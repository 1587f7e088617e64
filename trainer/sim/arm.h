/*
 * arm.h - the two-link arm of the paper: dynamics (two models), RK4 integration,
 * kinematics, and the collision, joint-limit and destination checks of one
 * control step. Hosted (trainer) code, double precision.
 *
 * The arm of a build has RLARM_JOINTS joints. The 2-joint build (build/rlarm)
 * implements this header in arm.c (the fast two-link code, both models) and
 * arm2.c; a build with more joints (build/rlarm3) implements the functions marked
 * "every build" in arm_n.c, over the scenario's n-link arm (sim/nlink.h, the
 * rigid model); the rest is two-link only.
 *
 * Frame (PAPER-NOTES): shoulder at the origin, x right, y up, gravity -y.
 * theta1 from the downward vertical, counter-clockwise positive; theta2 relative,
 * link 2's absolute angle phi = theta1 - theta2.
 *   elbow = l1 (sin th1, -cos th1);  tip = elbow + l2 (sin phi, -cos phi).
 */
#ifndef RLARM_ARM_H
#define RLARM_ARM_H

#include "sim/scenario.h"
#include "rlarm_reward.h"

/* Masses (kg), lengths (m) and g of Appendix A.3. */
#define ARM_M1 1.6
#define ARM_M2 0.6
#define ARM_M3 0.3
#define ARM_M4 0.5
#define ARM_L1 0.23
#define ARM_L2 0.25
#define ARM_L3 0.05
#define ARM_G 9.81

/* Joint state: angles (rad) and rates (rad/s). */
typedef struct {
    double th[RLARM_JOINTS];
    double thd[RLARM_JOINTS];
} arm_state_t;

/* Accelerations of the model at state s under torques tau (Nm).
 * paper: eqs. 16-17 with the gravity terms' sign fixed (PAPER-NOTES);
 * rigid: the physically consistent arm of PAPER-NOTES. */
void arm_accel(arm_model_t model, const arm_state_t *s, const double tau[2], double acc[2]);

/* Energy the model conserves with zero torque: paper: thd^T M thd + V with the
 * paper's M; rigid: K + V in absolute coordinates (PAPER-NOTES). J. */
double arm_energy(arm_model_t model, const arm_state_t *s);

/* One classical RK4 step of length h with constant torques. */
void arm_rk4(arm_model_t model, arm_state_t *s, const double tau[2], double h);

/* Elbow and tip positions (m) of angles th. */
void arm_fk(const double th[2], double elbow[2], double tip[2]);

/* The two inverse-kinematics solutions for tip position p (elbow-up/down order:
 * sol[0] has theta2 < 0). Returns the number of solutions inside the joint box of s (0..2)
 * after writing both; returns -1 when p is out of reach. */
int arm_ik(const scenario_t *s, const double p[2], double sol[2][2]);

/* Joint positions of angles th: p[0] the shoulder, p[j] joint j + 1, p[RLARM_JOINTS]
 * the tip (m). Every build. */
void arm_points(const scenario_t *s, const double th[RLARM_JOINTS],
                double p[RLARM_JOINTS + 1][2]);

/* Collision of configuration th in scenario s: fills ev (kind LIMIT with the joint,
 * OBSTACLE with the link, or NONE); ev->thd is left alone. Returns ev->kind != NONE.
 * Every build. */
int arm_collides(const scenario_t *s, const double th[RLARM_JOINTS], rl_event_t *ev);

/* One control step of s->dt under torques tau (saturated here to +/- torque_max):
 * RK4 substeps, and between and within them checks of joint limits, obstacles and
 * the destination (tip within tol and |th1dot| + |th2dot| <= arrive_speed) at
 * configurations no more than check_step apart for any point of
 * either link, in time order. The first event found ends the step: *st is then the
 * last configuration checked (at the event for success, just before it for a
 * collision) and ev->thd the rates there (the rates before the collision).
 * With no event, ev->kind = RL_EV_NONE and ev->thd are the rates at the end of the step.
 * free_arm != 0 ignores obstacles, limits and destination (the `simulate` command).
 * Every build (more joints: every link against every obstacle, every joint's limit). */
void arm_step(const scenario_t *s, arm_state_t *st, const double tau[RLARM_JOINTS],
              int free_arm, rl_event_t *ev);

/* 1 when the tip of configuration th is within s->tol of s->dest. Every build. */
int arm_at_dest(const scenario_t *s, const double th[RLARM_JOINTS]);

/* 1 when th may start a trial: collision-free and not already at the destination.
 * Every build. */
int arm_start_ok(const scenario_t *s, const double th[RLARM_JOINTS]);

/* The torques the arm gets for the asked-for tau: saturated to +/- torque_max, and
 * a NaN torque is none (PAPER-NOTES: the eligibility uses the asked-for torque, the
 * arm the saturated one). arm_step applies it; eval shows it in the trace. Every build (more joints: joint
 * j to +/- s->links.tau_max[j]). */
void arm_saturate(const scenario_t *s, const double tau[RLARM_JOINTS],
                  double out[RLARM_JOINTS]);

#endif /* RLARM_ARM_H */
