/*
 * simulate.c - `rlarm simulate`: integrate the free arm under given torques and
 * print its trajectory as CSV (for plotting, and for checking the dynamics
 * against an independent integrator).
 *
 * The arm is free: no obstacles, no joint limits, no destination, and no torque
 * saturation (the torques asked for are the torques applied), so the command
 * shows the model alone. It uses arm_step with free_arm = 1, the training path.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "io/fio.h"
#include "io/numlist.h"
#include "io/path.h"
#include "sim/arm.h"

#define SIM_CMD "simulate"
#define SIM_MAX_STEPS 1000000L
#define SIM_MAX_TORQUE 1e4  /* Nm */
#define SIM_MAX_ANGLE 1e3   /* rad */
#define SIM_MAX_RATE 1e4    /* rad/s */
#define SIM_MAX_WORK 1e8    /* RK4 substeps of one run (steps x dt / substep): minutes */

/* The value names of --state and --torque for this build's joints. */
#if RLARM_JOINTS == 2
#define SIM_STATE_NAMES "TH1,TH1DOT,TH2,TH2DOT"
#define SIM_TORQUE_NAMES "T1,T2"
#define SIM_TORQUE_LINE "'tau1,tau2'"
#define SIM_MODEL_HELP "dynamics: paper (eqs. 16-17, gravity sign fixed) or rigid (default paper)"
#define SIM_COLUMNS "theta1,theta1dot,theta2,theta2dot"
#elif RLARM_JOINTS == 3
#define SIM_STATE_NAMES "TH1,TH1DOT,TH2,TH2DOT,TH3,TH3DOT"
#define SIM_TORQUE_NAMES "T1,T2,T3"
#define SIM_TORQUE_LINE "'tau1,tau2,tau3'"
#define SIM_MODEL_HELP "dynamics: rigid, the three-link arm's only model (default rigid)"
#define SIM_COLUMNS "theta1,theta1dot,theta2,theta2dot,theta3,theta3dot"
#else
#error "no simulate options for this RLARM_JOINTS (2 or 3)"
#endif

/* Options as parsed. */
typedef struct {
    int model;          /* --model: arm_model_t */
    double state[2 * RLARM_JOINTS];   /* --state: th1, th1dot, th2, th2dot[, th3, th3dot] */
    double torque[RLARM_JOINTS];      /* --torque */
    const char *file;   /* --torques, or NULL */
    long steps;         /* --steps */
    double dt, substep; /* --dt, --substep */
} sim_opts_t;

#define O(f) offsetof(sim_opts_t, f)
static const cli_opt_t sim_opts[] = {
    {"--model", CLI_ENUM, NULL, O(model), 0, 0, 0, arm_model_name, NULL, 0, SIM_MODEL_HELP},
    {"--state", CLI_DOUBLES, SIM_STATE_NAMES, O(state), -SIM_MAX_RATE, SIM_MAX_RATE,
     RLARM_STATE, NULL, NULL, 1, "initial angles (rad, each within 1000) and rates (rad/s)"},
    {"--torque", CLI_DOUBLES, SIM_TORQUE_NAMES, O(torque), -SIM_MAX_TORQUE, SIM_MAX_TORQUE,
     RLARM_JOINTS, NULL, NULL, 0, "constant torques for every step, Nm (this or --torques)"},
    {"--torques", CLI_STRING, "FILE", O(file), 0, IO_NAME_MAX, 0, NULL, NULL, 0,
     "one " SIM_TORQUE_LINE " line per control step, at least N lines (this or --torque)"},
    {"--steps", CLI_INT, "N", O(steps), 0, SIM_MAX_STEPS, 0, NULL, NULL, 1,
     "control steps to integrate"},
    {"--dt", CLI_DOUBLE, "SECONDS", O(dt), 1e-6, 10.0, 0, NULL, NULL, 0,
     "control interval (default 0.02)"},
    {"--substep", CLI_DOUBLE, "SECONDS", O(substep), 1e-7, 10.0, 0, NULL, NULL, 0,
     "RK4 step, dt a whole multiple of it (default 0.01)"},
};
#undef O

const cli_cmd_t cli_simulate = {
    SIM_CMD, "integrate the free arm and print CSV",
    "Integrates the free arm (RK4) for N control steps of dt with substeps of substep\n"
    "and prints CSV on stdout: step,t," SIM_COLUMNS ",tip_x,tip_y for\n"
    "steps 0..N, every number as %.17g. Angles rad, rates rad/s, torques Nm, tip m.\n"
    "The arm is free: no obstacles, no joint limits, no destination, and no torque\n"
    "saturation (the given torques are applied as they are). At most 1e8 substeps\n"
    "(steps x dt / substep) per run; the run stops with an error (exit 1) at the\n"
    "first state that is not finite.",
    sim_opts, sizeof sim_opts / sizeof sim_opts[0], cmd_simulate};

/* What the table cannot say: the angles' bound, one torque source, dt / substep. */
static int check_opts(const sim_opts_t *o, unsigned long given)
{
    const double r = o->dt / o->substep;
    for (int j = 0; j < RLARM_JOINTS; j++)
        if (fabs(o->state[2 * j]) > SIM_MAX_ANGLE)
            return cli_error(SIM_CMD, "--state: angles must be in [%g, %g] rad", -SIM_MAX_ANGLE,
                             SIM_MAX_ANGLE);
    if (RLARM_JOINTS > 2 && o->model != ARM_MODEL_RIGID)
        return cli_error(SIM_CMD, "--model: the paper model has two links (allowed: rigid)");
    if (cli_given(&cli_simulate, given, "--torque") == (o->file != NULL))
        return cli_error(SIM_CMD, "give exactly one of --torque and --torques");
    if (o->substep > o->dt || fabs(r - floor(r + 0.5)) > 1e-9 || r > 1e6)
        return cli_error(SIM_CMD,
                         "--substep: %g must divide --dt = %g a whole number of times "
                         "(allowed: 1 to 1000000)",
                         o->substep, o->dt);
    if ((double)o->steps * floor(r + 0.5) > SIM_MAX_WORK)
        return cli_error(SIM_CMD, "--steps: %ld steps of %.0f substeps each are more than %g "
                                  "substeps (allowed: steps x dt / substep <= %g)",
                         o->steps, floor(r + 0.5), SIM_MAX_WORK, SIM_MAX_WORK);
    return 0;
}

/* One SIM_TORQUE_LINE line, its line ending already removed. */
static int parse_torque_line(const char *line, double tau[RLARM_JOINTS])
{
    if (numlist_parse(line, RLARM_JOINTS, 0, tau) != 0)
        return -1;
    for (int j = 0; j < RLARM_JOINTS; j++)
        if (fabs(tau[j]) > SIM_MAX_TORQUE)
            return -1;
    return 0;
}

/* Reads n torque pairs from path into tau (2 n doubles): lines of any length, each
 * clean text (fio_text_line: a byte-order mark and CR LF endings are taken). 0, or
 * 2 after the message (a bad file, or one that cannot be read). */
static int read_torques(const char *path, long n, double *tau)
{
    char err[IO_PATH_MAX + 200], why[160];
    FILE *fp = fio_open_read(path, "r", err, sizeof err);
    if (fp == NULL)
        return cli_error(SIM_CMD, "--torques: %s", err);
    char *buf = NULL;
    size_t cap = 0;
    int rc = 0;
    for (long k = 0; k < n && rc == 0; k++) {
        const ssize_t got = getline(&buf, &cap, fp);
        size_t len = got < 0 ? 0 : (size_t)got;
        const char *bad = got < 0 ? NULL : fio_text_line(buf, &len, k == 0, why, sizeof why);
        if (got < 0)
            rc = cli_error(SIM_CMD, "--torques: %s:%ld: missing line: the file has %ld lines, "
                                    "--steps needs %ld", path, k + 1, k, n);
        else if (bad)
            rc = cli_error(SIM_CMD, "--torques: %s:%ld: %s", path, k + 1, bad);
        else {
            while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r'))
                buf[--len] = '\0';
            if (parse_torque_line(buf, tau + RLARM_JOINTS * k) != 0)
                rc = cli_error(SIM_CMD, "--torques: %s:%ld: not " SIM_TORQUE_LINE " with each "
                                        "in [%g, %g] Nm", path, k + 1, -SIM_MAX_TORQUE, SIM_MAX_TORQUE);
        }
    }
    free(buf);
    fclose(fp);
    return rc;
}

static void print_row(const scenario_t *s, long step, double t, const arm_state_t *st)
{
    double p[RLARM_JOINTS + 1][2];
    arm_points(s, st->th, p);
    printf("%ld,%.17g", step, t);
    for (int j = 0; j < RLARM_JOINTS; j++)
        printf(",%.17g,%.17g", st->th[j], st->thd[j]);
    printf(",%.17g,%.17g\n", p[RLARM_JOINTS][0], p[RLARM_JOINTS][1]);
}

/* Integrates and prints; tau is 2 doubles per step, or NULL for the constant torque. */
static int run(const sim_opts_t *o, const double *tau)
{
    scenario_t scn;
    arm_state_t st;
    for (int j = 0; j < RLARM_JOINTS; j++) {
        st.th[j] = o->state[2 * j];
        st.thd[j] = o->state[2 * j + 1];
    }
    rl_event_t ev;
    scn_default(&scn);
    scn.model = (arm_model_t)o->model;
    scn.dt = o->dt;
    scn.substep = o->substep;
    scn.torque_max = HUGE_VAL; /* no saturation: see the header comment */
    for (int j = 0; j < scn.links.n; j++)
        scn.links.tau_max[j] = HUGE_VAL;
    printf("step,t," SIM_COLUMNS ",tip_x,tip_y\n");
    print_row(&scn, 0, 0.0, &st);
    for (long k = 0; k < o->steps; k++) {
        arm_step(&scn, &st, tau != NULL ? tau + RLARM_JOINTS * k : o->torque, 1, &ev);
        int finite = 1;
        for (int j = 0; j < RLARM_JOINTS; j++)
            finite &= isfinite(st.th[j]) && isfinite(st.thd[j]);
        if (!finite) {
            fflush(stdout);
            fprintf(stderr, "rlarm %s: step %ld: the state is not finite (the arm spun up "
                            "without bound: smaller --substep or torques); stopped\n",
                    SIM_CMD, k + 1);
            return 1;
        }
        print_row(&scn, k + 1, (double)(k + 1) * scn.dt, &st);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "rlarm %s: write error on stdout\n", SIM_CMD);
        return 1;
    }
    return 0;
}

int cmd_simulate(int argc, char **argv)
{
    sim_opts_t o;
    unsigned long given;
    memset(&o, 0, sizeof o);
    o.model = RLARM_JOINTS == 2 ? ARM_MODEL_PAPER : ARM_MODEL_RIGID; /* scn_default's */
    o.dt = 0.02;
    o.substep = 0.01;
    const int rc0 = cli_parse(&cli_simulate, argc, argv, &o, &given);
    if (rc0 != 0)
        return cli_exit(rc0);
    if (check_opts(&o, given) != 0)
        return EXIT_BADARG;
    if (o.file == NULL)
        return run(&o, NULL);
    double *tau = malloc(o.steps > 0 ? (size_t)o.steps * RLARM_JOINTS * sizeof *tau : sizeof *tau);
    if (tau == NULL) {
        fprintf(stderr, "rlarm %s: out of memory for %ld torques\n", SIM_CMD, o.steps);
        return 1;
    }
    int rc = read_torques(o.file, o.steps, tau);
    if (rc == 0)
        rc = run(&o, tau);
    free(tau);
    return rc;
}
