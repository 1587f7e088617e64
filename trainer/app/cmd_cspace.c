/* cmd_cspace.c - `rlarm cspace`: the configuration-space map as CSV. */
#include <stdio.h>
#include <string.h>

#include "app/cli.h"
#include "io/scenario_file.h"
#include "sim/cspace.h"

#define CMD "cspace"

int cmd_cspace(int argc, char **argv)
{
    static scenario_t scn;
    static cspace_t map;
    char err[512];
    scn_default(&scn);
    for (int i = 1; i < argc; i++) {
        const char *v;
        if (!strcmp(argv[i], "--help")) {
            puts("usage: rlarm cspace [--scenario FILE]\n"
                 "Prints i1,i2,theta1,theta2,label for the 240 x 240 grid over the joint box\n"
                 "(label 0 blocked, 1 free but trapped, 2 free and reachable).");
            return 0;
        } else if (strcmp(argv[i], "--scenario") != 0) {
            return cli_error(CMD, "unknown option '%s' (see --help)", argv[i]);
        } else if (!(v = cli_value(CMD, argc, argv, &i))) {
            return EXIT_BADARG;
        } else if (scn_load(&scn, v, err, sizeof err) != 0) {
            return cli_error(CMD, "%s", err);
        }
    }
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
