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
    "Prints i1,i2,theta1,theta2,label for the 240 x 240 grid over the joint box\n"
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
    puts("i1,i2,theta1,theta2,label");
    for (int a = 0; a < CSPACE_N; a++)
        for (int b = 0; b < CSPACE_N; b++)
            printf("%d,%d,%.6f,%.6f,%d\n", a, b,
                   map.th_min[0] + (map.th_max[0] - map.th_min[0]) * (a + 0.5) / CSPACE_N,
                   map.th_min[1] + (map.th_max[1] - map.th_min[1]) * (b + 0.5) / CSPACE_N,
                   map.cell[a][b]);
    return 0;
}
