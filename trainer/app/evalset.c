/* evalset.c - tables and start set for `eval` and `pil` (see evalset.h). */
#include "app/evalset.h"

#include "app/cli.h"
#include "sim/scenario_check.h"

int evalset_open(evalset_t *e, const char *cmd, const char *tables, const char *scn_path,
                 int n_random, unsigned long seed)
{
    return evalset_open_task(e, cmd, tables, scn_path, n_random, seed, NULL, 0);
}

int evalset_open_task(evalset_t *e, const char *cmd, const char *tables, const char *scn_path,
                      int n_random, unsigned long seed, const double *dest, int jump)
{
    char err[512];
    if (tbl_open(tables, scn_path, &e->scn, &e->meta, e->w, sizeof e->w / sizeof e->w[0], err,
                 sizeof err) != 0)
        return cli_error(cmd, "%s", err);
    if (dest) {
        e->scn.dest[0] = dest[0];
        e->scn.dest[1] = dest[1];
        if (scn_validate(&e->scn, err, sizeof err) != 0)
            return cli_error(cmd, "--dest: %s", err);
    }
    cspace_build(&e->map, &e->scn);
#if RLARM_GOAL_INPUTS > 0
    if (!dest) {
        e->n = eval_goal_pairs(&e->scn, &e->map, jump, e->starts, EVAL_MAX_STARTS, &e->n_pairs);
        return 0;
    }
#else
    (void)jump;
#endif
    e->n = eval_starts(&e->scn, &e->map, n_random, seed, e->starts, EVAL_MAX_STARTS);
    e->n_pairs = e->n;
    return 0;
}
