/*
 * core_status.h - the names of the freestanding core's status codes (CMAC_E_*,
 * LEARNER_E_*, CTRL_E_* of include/), for the trainer's messages: the core itself
 * carries no strings. Each table is indexed by -code with designated initializers;
 * a code the table does not know is "unknown code".
 */
#ifndef RLARM_CORE_STATUS_H
#define RLARM_CORE_STATUS_H

/* "CMAC_E_SIZE (size is 0, above the capacity, or hashed and not a power of two)" */
const char *cmac_status_name(int code);
const char *learner_status_name(int code);
const char *ctrl_status_name(int code);

#endif /* RLARM_CORE_STATUS_H */
