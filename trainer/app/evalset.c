/* evalset.c - tables and start set for `eval` and `pil` (see evalset.h). */
#include "app/evalset.h"

#include "app/cli.h"

int evalset_open(evalset_t *e, const char *cmd, const char *tables, const char *scn_path,
                 int n_random, unsigned long seed)
{
    char err[512];
    if (tbl_open(tables, scn_path, &e->scn, &e->meta, e->w, sizeof e->w / sizeof e->w[0], err,
                 sizeof err) != 0)
        return cli_error(cmd, "%s", err);
    cspace_build(&e->map, &e->scn);
    e->n = eval_starts(&e->scn, &e->map, n_random, seed, e->starts, EVAL_MAX_STARTS);
    return 0;
}
