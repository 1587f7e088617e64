/* scenario.c - the default task of PAPER-NOTES (see scenario.h). */
#include "sim/scenario.h"

#include <stddef.h>
#include <string.h>

const char *const arm_model_name[ARM_MODEL_COUNT + 1] = {
    [ARM_MODEL_PAPER] = "paper",
    [ARM_MODEL_RIGID] = "rigid",
    [ARM_MODEL_COUNT] = NULL,
};

void scn_default(scenario_t *s)
{
    static const scn_rect_t obs[3] = {
        {-0.40, -0.06, -0.10, 0.00}, /* A: shelf left, just below the shoulder */
        {0.06, 0.30, 0.30, 0.48},    /* B: top right */
        {0.26, -0.02, 0.48, 0.10},   /* C: right, below B */
    };
    memset(s, 0, sizeof *s);
    s->model = RLARM_JOINTS == 2 ? ARM_MODEL_PAPER : ARM_MODEL_RIGID;
    s->dt = 0.02;
    s->substep = 0.01;
    s->torque_max = 20.0;
    s->th_min[0] = SCN_PI / 4.0;
    s->th_max[0] = 7.0 * SCN_PI / 4.0;
    for (int j = 1; j < RLARM_JOINTS; j++) {
        s->th_min[j] = -3.0 * SCN_PI / 4.0;
        s->th_max[j] = 3.0 * SCN_PI / 4.0;
    }
    s->dest[0] = -0.193;
    s->dest[1] = 0.395;
    s->tol = 0.03;
    s->check_step = 0.01;
    s->arrive_speed = SCN_NO_SPEED_LIMIT;
    s->max_steps = 100;
    s->n_obstacles = 3;
    memcpy(s->obs, obs, sizeof obs);
#if RLARM_GOAL_INPUTS > 0
    s->goal_margin = 0.05;
#endif
#if RLARM_JOINTS == 2
    nlink_paper_arm(&s->links);
#elif RLARM_JOINTS == 3
    nlink_three_arm(&s->links);
#else
#error "no default arm for this RLARM_JOINTS (2 or 3)"
#endif
}

