/* cmd_scenario.c - `rlarm scenario`: the scenario and the arm's geometry as JSON,
 * so that the Python tools draw what the trainer simulates (no second copy). */
#include <stddef.h>
#include <stdio.h>

#include "app/cli.h"
#include "io/path.h"
#include "io/scenario_file.h"
#include "sim/arm.h"

#define CMD "scenario"

typedef struct {
    const char *scenario; /* --scenario */
} scenario_opts_t;

static const cli_opt_t scenario_opts[] = {
    {"--scenario", CLI_STRING, "FILE", offsetof(scenario_opts_t, scenario), 0, IO_NAME_MAX, 0,
     NULL, NULL, 0, "the scenario file (default: the built-in scenario)"},
};

const cli_cmd_t cli_scenario = {
    CMD, "print the scenario and the arm's geometry as JSON",
    "Prints one JSON object: the scenario's fields as the trainer reads them (defaults\n"
    "filled in), its hash (scn_hash), the link lengths, and the two inverse-kinematics\n"
    "solutions (theta1, theta2) of the destination, theta2 < 0 first (build/rlarm3:\n"
    "three limits and links, no solutions).",
    scenario_opts, sizeof scenario_opts / sizeof scenario_opts[0], cmd_scenario};

/* ', "name": [v0, v1, ...]' of n numbers. */
static void list(const char *name, const double *v, int n)
{
    printf(", \"%s\": [", name);
    for (int k = 0; k < n; k++)
        printf("%s%.9g", k ? ", " : "", v[k]);
    putchar(']');
}

int cmd_scenario(int argc, char **argv)
{
    static scenario_t s;
    char err[512];
    scenario_opts_t o = {NULL};
    const int prc = cli_parse(&cli_scenario, argc, argv, &o, NULL);
    if (prc != 0)
        return cli_exit(prc);
    if (scn_open(&s, o.scenario, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    printf("{\"model\": \"%s\", \"dt\": %.9g, \"substep\": %.9g, \"torque_max\": %.9g",
           arm_model_name[s.model], s.dt, s.substep, s.torque_max);
    list("th_min", s.th_min, RLARM_JOINTS);
    list("th_max", s.th_max, RLARM_JOINTS);
    list("dest", s.dest, 2);
    printf(", \"tol\": %.9g, \"arrive_speed\": %.9g, \"check_step\": %.9g, \"max_steps\": %d",
           s.tol, s.arrive_speed, s.check_step, s.max_steps);
    fputs(",\n \"obstacles\": [", stdout);
    for (int k = 0; k < s.n_obstacles; k++)
        printf("%s[%.9g, %.9g, %.9g, %.9g]", k ? ", " : "", s.obs[k].x0, s.obs[k].y0,
               s.obs[k].x1, s.obs[k].y1);
    printf("],\n \"hash\": %lu", scn_hash(&s));
#if RLARM_JOINTS == 2
    /* the two-link arm's lengths are arm.h's; inverse kinematics is two-link only */
    const double links[2] = {ARM_L1, ARM_L2};
    double ik[2][2];
    const int inside = arm_ik(&s, s.dest, ik);
#else
    const double *links = s.links.l;
    double ik[2][2];
    const int inside = -1;
#endif
    list("links", links, RLARM_JOINTS);
    fputs(", \"ik\": [", stdout);
    for (int k = 0; k < 2 && inside >= 0; k++)
        printf("%s[%.9g, %.9g]", k ? ", " : "", ik[k][0], ik[k][1]);
    puts("]}");
    return 0;
}
