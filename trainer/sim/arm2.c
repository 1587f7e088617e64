/* arm2.c - the joint positions of the 2-joint build (arm.h), from arm_fk. */
#include "sim/arm.h"

void arm_points(const scenario_t *s, const double th[RLARM_JOINTS],
                double p[RLARM_JOINTS + 1][2])
{
    (void)s; /* the two-link arm's lengths are built in (arm.h) */
    p[0][0] = p[0][1] = 0.0;
    arm_fk(th, p[1], p[2]);
}
