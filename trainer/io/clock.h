/* clock.h - the host's monotonic clock (wall time of runs, waits on the PIL link). */
#ifndef RLARM_CLOCK_H
#define RLARM_CLOCK_H

/* Seconds of CLOCK_MONOTONIC. */
double clock_now_s(void);

#endif /* RLARM_CLOCK_H */
