/* evalset.h - what `eval` and `pil` start from: trained tables opened for their
 * scenario, and the evaluation's start set (learn/eval.h) of that scenario. */
#ifndef RLARM_EVALSET_H
#define RLARM_EVALSET_H

#include "io/tables.h"
#include "learn/eval.h"
#include "sim/cspace.h"

typedef struct {
    scenario_t scn;                                  /* the tables' scenario, their model */
    cspace_t map;                                    /* its configuration-space map */
    tbl_meta_t meta;                                 /* the tables' header */
    float w[RLARM_CMAC_CAPACITY * RLARM_FUNCS];      /* their weights */
    eval_start_t starts[EVAL_MAX_STARTS];            /* the start set */
    int n;                                           /* its size */
    int n_pairs;   /* goal set: the random pairs come first, the destination grid after */
} evalset_t;

/* Open tables for the scenario file scn_path (NULL: the built-in scenario) and build
 * the fixed start set plus n_random random starts from seed (goal builds: the goal
 * evaluation set, eval_goal_pairs). 0, or EXIT_BADARG after printing cmd's error. */
int evalset_open(evalset_t *e, const char *cmd, const char *tables, const char *scn_path,
                 int n_random, unsigned long seed);

/* evalset_open with a task: dest != NULL evaluates the fixed start set (and the
 * random starts) at destination dest instead of the scenario's (checked as a
 * scenario's dest; any build: a fixed-D table at another D); in goal builds without
 * dest, jump > 0 makes the goal set's destinations jump at that step. */
int evalset_open_task(evalset_t *e, const char *cmd, const char *tables, const char *scn_path,
                      int n_random, unsigned long seed, const double *dest, int jump);

#endif /* RLARM_EVALSET_H */
