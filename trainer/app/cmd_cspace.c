/* cmd_cspace.c - `rlarm cspace`: the configuration-space map as CSV. */
#include <stddef.h>
#include <stdio.h>

#include "app/cli.h"
#include "io/path.h"
#include "io/scenario_file.h"
#include "sim/cspace.h"

#define CMD "cspace"

typedef struct {
    const char *scenario; /* --scenario */
} cspace_opts_t;

static const cli_opt_t cspace_opts[] = {
    {"--scenario", CLI_STRING, "FILE", offsetof(cspace_opts_t, scenario), 0, IO_NAME_MAX, 0, NULL, NULL,
     0, "the scenario file (default: the built-in scenario)"},
};

const cli_cmd_t cli_cspace = {
    CMD, "print the configuration-space map as CSV",
#if RLARM_JOINTS == 2
    "Prints i1,i2,theta1,theta2,label for the 240 x 240 grid over the joint box\n"
#else
    "Prints i1,i2,i3,theta1,theta2,theta3,label for the 100 x 100 x 100 grid over the\n"
    "joint box\n"
#endif
    "(label 0 blocked, 1 free but trapped, 2 free and reachable).",
    cspace_opts, sizeof cspace_opts / sizeof cspace_opts[0], cmd_cspace};

int cmd_cspace(int argc, char **argv)
{
    static scenario_t scn;
    static cspace_t map;
    char err[512];
    cspace_opts_t o = {NULL};
    const int prc = cli_parse(&cli_cspace, argc, argv, &o, NULL);
    if (prc != 0)
        return cli_exit(prc);
    if (scn_open(&scn, o.scenario, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    cspace_build(&map, &scn);
    for (int j = 0; j < RLARM_JOINTS; j++)
        printf("i%d,", j + 1);
    for (int j = 0; j < RLARM_JOINTS; j++)
        printf("theta%d,", j + 1);
    puts("label");
    for (int c = 0; c < CSPACE_CELLS; c++) {
        int i[RLARM_JOINTS];
        for (int j = RLARM_JOINTS - 1, r = c; j >= 0; j--, r /= CSPACE_N)
            i[j] = r % CSPACE_N;
        for (int j = 0; j < RLARM_JOINTS; j++)
            printf("%d,", i[j]);
        for (int j = 0; j < RLARM_JOINTS; j++)
            printf("%.6f,", map.th_min[j] + (map.th_max[j] - map.th_min[j]) * (i[j] + 0.5) / CSPACE_N);
        printf("%d\n", map.cell[c]);
    }
    return 0;
}
