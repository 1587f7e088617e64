/* reward.c - the reinforcement schedule of Section 7 (see rlarm_reward.h). */
#include "rlarm_reward.h"

#include <math.h>

#define SPEED_LIMIT 10.0f /* rad/s: rule 3 */

float reward_schedule(const rl_event_t *ev)
{
    switch (ev->kind) {
    case RL_EV_SUCCESS: {
        float speed = 0.0f;
        for (int j = 0; j < RLARM_JOINTS; j++)
            speed += fabsf(ev->thd[j]);
        return 50.0f + 50.0f * expf(-speed);
    }
    case RL_EV_OBSTACLE:
    case RL_EV_LIMIT: {
        /* an out-of-range joint is charged to joint 0, never read out of bounds */
        const int j = ev->joint >= 0 && ev->joint < RLARM_JOINTS ? ev->joint : 0;
        const float r = -5.0f * fabsf(ev->thd[j]);
        /* "subject to the maximum negative reinforcement -50"; NaN rates also give -50 */
        return r >= -50.0f ? r : -50.0f;
    }
    case RL_EV_NONE:
    default:
        for (int j = 0; j < RLARM_JOINTS; j++)
            if (!(fabsf(ev->thd[j]) > SPEED_LIMIT))
                return 0.0f;
        return -10.0f;
    }
}

int reward_terminal(rl_event_kind_t kind)
{
    return kind == RL_EV_SUCCESS || kind == RL_EV_OBSTACLE || kind == RL_EV_LIMIT;
}
