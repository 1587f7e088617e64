/*
 * scenario_check.h - the consistency checks of a scenario (every number in its
 * range, substep <= dt with dt a whole multiple, joint limits ordered, obstacles
 * meeting the reachable disc, destination reachable and free, room for starts).
 *
 * The field table here is also the key table of the file reader
 * (io/scenario_file.h): one list of names and ranges for both.
 */
#ifndef RLARM_SCENARIO_CHECK_H
#define RLARM_SCENARIO_CHECK_H

#include <stddef.h>
#include "sim/scenario.h"

/* The keys of a file; SCN_F_OBS may repeat. Also the fields consistency errors name. */
typedef enum {
    SCN_F_MODEL,
    SCN_F_DT,
    SCN_F_SUBSTEP,
    SCN_F_TORQUE,
    SCN_F_MAXSTEPS,
    SCN_F_TH1MIN,
    SCN_F_TH1MAX,
    SCN_F_TH2MIN,
    SCN_F_TH2MAX,
    SCN_F_DEST,
    SCN_F_TOL,
    SCN_F_CHECK,
    SCN_F_ARRIVE,
    SCN_F_OBS,
#if RLARM_GOAL_INPUTS > 0
    SCN_F_GOALMARGIN, /* goal builds only: the other builds' files and hashes stay as they were */
#endif
    SCN_F_COUNT
} scn_field_t;

/* A consistency failure: the field to name and the other fields involved. */
typedef struct {
    scn_field_t field; /* SCN_F_COUNT: not a known field (name says what) */
    unsigned involved; /* bit mask of scn_field_t */
    char name[40];     /* what the message names: the field, or an unknown key */
    char msg[200];
} scn_fail_t;

#define SCN_BIT(f) (1u << (f))

/* The name of each field (the file's key) and the allowed range of each
 * number-valued one (unit of the field). */
typedef struct {
    double lo, hi;
} scn_range_t;
extern const char *const scn_field_name[SCN_F_COUNT];
extern const scn_range_t scn_field_range[SCN_F_COUNT];

/* Fill e (field f, the other fields involved, a printf message); returns -1. */
int scn_fail(scn_fail_t *e, scn_field_t f, unsigned involved, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* 1 when v is in field f's range. */
int scn_in_range(scn_field_t f, double v);

/* One obstacle: corners in range, non-empty, meeting the reachable disc. 0 or -1 (e). */
int scn_check_obstacle(const scn_rect_t *r, scn_fail_t *e);

#if RLARM_GOAL_INPUTS > 0
/* 1 when point p (m) is at least s->goal_margin from every obstacle (the distance
 * from a point to a closed rectangle): a destination the goal trainer may draw. */
int scn_dest_clear(const scenario_t *s, const double p[2]);
#endif

/* The whole scenario, in the order ranges, timing, limits, destination, room. 0 or -1 (e). */
int scn_check(const scenario_t *s, scn_fail_t *e);

/* scn_check with the failure as one line "FIELD: message" in err. 0 or -1. */
int scn_validate(const scenario_t *s, char *err, size_t errlen);

#endif /* RLARM_SCENARIO_CHECK_H */
