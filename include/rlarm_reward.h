/*
 * rlarm_reward.h - the reinforcement schedule of Section 7, and the events it reads.
 */
#ifndef RLARM_REWARD_H
#define RLARM_REWARD_H

#include "rlarm_config.h"

/* What ended (or did not end) a control step; the first in time decides. */
typedef enum {
    RL_EV_NONE = 0,      /* nothing: the trial goes on */
    RL_EV_SUCCESS = 1,   /* the tip reached the destination */
    RL_EV_OBSTACLE = 2,  /* link `joint` touched an obstacle */
    RL_EV_LIMIT = 3      /* joint `joint` reached its limit */
} rl_event_kind_t;

/* An event and the joint rates just before it (rad/s). */
typedef struct {
    rl_event_kind_t kind; /* see above */
    int joint;            /* link or joint involved (0-based), for OBSTACLE and LIMIT */
    float thd[RLARM_JOINTS]; /* rates at the event: before the collision, at arrival */
} rl_event_t;

/* Section 7, in order:
 *  1. success:   r = 50 + 50 exp(-sum_j |thd_j|)
 *  2. collision (obstacle of link j, or limit of joint j): r = -5 |thd_j|, at least -50
 *  3. otherwise, if every |thd_j| > 10 rad/s: r = -10 (the trial goes on)
 *  4. otherwise r = 0.
 * thd are the event's rates for 1 and 2, the rates at the end of the step for 3. */
float reward_schedule(const rl_event_t *ev);

/* 1 when the event ends the trial (success or collision). */
int reward_terminal(rl_event_kind_t kind);

#endif /* RLARM_REWARD_H */
