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
                 "(label 0 blocked, 1 free but trapped, 2 free and reachable). rlarm3: the\n"
                 "100 x 100 x 100 grid, with i3 and theta3.");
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
