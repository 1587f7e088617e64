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
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/arm.h"
#include "app/cli.h"
#include "io/fio.h"

#define SIM_CMD "simulate"
#define SIM_MAX_STEPS 1000000L
#define SIM_MAX_TORQUE 1e4  /* Nm */
#define SIM_MAX_ANGLE 1e3   /* rad */
#define SIM_MAX_RATE 1e4    /* rad/s */
#define SIM_MAX_WORK 1e8    /* RK4 substeps of one run (steps x dt / substep): minutes */

static const char sim_usage[] =
    "usage: rlarm simulate [--model paper|rigid] --state TH1,TH1DOT,TH2,TH2DOT\n"
    "                      (--torque T1,T2 | --torques FILE) --steps N\n"
    "                      [--dt SECONDS] [--substep SECONDS]\n"
    "\n"
    "Integrates the free arm (RK4) for N control steps of dt (default 0.02 s) with\n"
    "substeps of substep (default 0.01 s; dt must be a whole multiple of it) and\n"
    "prints CSV on stdout: step,t,theta1,theta1dot,theta2,theta2dot,tip_x,tip_y for\n"
    "steps 0..N, every number as %.17g. Angles rad, rates rad/s, torques Nm, tip m.\n"
    "The arm is free: no obstacles, no joint limits, no destination, and no torque\n"
    "saturation (the given torques are applied as they are). At most 1e8 substeps\n"
    "(steps x dt / substep) per run; the run stops with an error (exit 1) at the\n"
    "first state that is not finite.\n"
    "  --model     dynamics: paper (eqs. 16-17, gravity sign fixed; default) or rigid\n"
    "  --torque    constant torques for every step\n"
    "  --torques   FILE with one 'tau1,tau2' line per control step (at least N lines)\n";

/* Options as parsed. */
typedef struct {
    scenario_t scn;     /* model, dt, substep; the rest unused by the free arm */
    arm_state_t start;  /* initial state */
    double torque[2];   /* --torque */
    const char *file;   /* --torques, or NULL */
    int have_torque;    /* --torque given */
    int have_state;     /* --state given */
    long steps;         /* --steps, -1 if missing */
} sim_opts_t;

static int parse_model(const char *v, arm_model_t *m)
{
    if (strcmp(v, "paper") == 0)
        *m = ARM_MODEL_PAPER;
    else if (strcmp(v, "rigid") == 0)
        *m = ARM_MODEL_RIGID;
    else
        return cli_error(SIM_CMD, "--model: '%s' is not a model (allowed: paper, rigid)", v);
    return 0;
}

static int parse_state(const char *v, arm_state_t *st)
{
    double x[4];
    if (cli_doubles(SIM_CMD, "--state", v, 4, -SIM_MAX_RATE, SIM_MAX_RATE, x) != 0)
        return -1;
    if (fabs(x[0]) > SIM_MAX_ANGLE || fabs(x[2]) > SIM_MAX_ANGLE)
        return cli_error(SIM_CMD, "--state: angles must be in [%g, %g] rad", -SIM_MAX_ANGLE,
                         SIM_MAX_ANGLE);
    st->th[0] = x[0];
    st->thd[0] = x[1];
    st->th[1] = x[2];
    st->thd[1] = x[3];
    return 0;
}

/* One option at argv[*i]; 0, or non-zero after printing the error. */
static int parse_option(sim_opts_t *o, int argc, char **argv, int *i)
{
    const char *name = argv[*i];
    const char *v = cli_value(SIM_CMD, argc, argv, i);
    if (v == NULL)
        return -1;
    if (strcmp(name, "--model") == 0)
        return parse_model(v, &o->scn.model);
    if (strcmp(name, "--state") == 0) {
        o->have_state = 1;
        return parse_state(v, &o->start);
    }
    if (strcmp(name, "--torque") == 0) {
        o->have_torque = 1;
        return cli_doubles(SIM_CMD, "--torque", v, 2, -SIM_MAX_TORQUE, SIM_MAX_TORQUE,
                           o->torque);
    }
    if (strcmp(name, "--torques") == 0) {
        o->file = v;
        return 0;
    }
    if (strcmp(name, "--steps") == 0)
        return cli_long(SIM_CMD, "--steps", v, 0, SIM_MAX_STEPS, &o->steps);
    if (strcmp(name, "--dt") == 0)
        return cli_double(SIM_CMD, "--dt", v, 1e-6, 10.0, &o->scn.dt);
    if (strcmp(name, "--substep") == 0)
        return cli_double(SIM_CMD, "--substep", v, 1e-7, 10.0, &o->scn.substep);
    return cli_error(SIM_CMD, "unknown option '%s' (see --help)", name);
}

/* Required options and the dt/substep relation. */
static int check_opts(const sim_opts_t *o)
{
    double r = o->scn.dt / o->scn.substep;
    if (!o->have_state)
        return cli_error(SIM_CMD, "--state is required (see --help)");
    if (o->steps < 0)
        return cli_error(SIM_CMD, "--steps is required (see --help)");
    if (o->have_torque == (o->file != NULL))
        return cli_error(SIM_CMD, "give exactly one of --torque and --torques");
    if (o->scn.substep > o->scn.dt || fabs(r - floor(r + 0.5)) > 1e-9 || r > 1e6)
        return cli_error(SIM_CMD,
                         "--substep: %g must divide --dt = %g a whole number of times "
                         "(allowed: 1 to 1000000)",
                         o->scn.substep, o->scn.dt);
    if ((double)o->steps * floor(r + 0.5) > SIM_MAX_WORK)
        return cli_error(SIM_CMD, "--steps: %ld steps of %.0f substeps each are more than %g "
                                  "substeps (allowed: steps x dt / substep <= %g)",
                         o->steps, floor(r + 0.5), SIM_MAX_WORK, SIM_MAX_WORK);
    return 0;
}

static int parse_args(sim_opts_t *o, int argc, char **argv)
{
    memset(o, 0, sizeof *o);
    scn_default(&o->scn);
    o->scn.torque_max = HUGE_VAL; /* no saturation: see the header comment */
    o->steps = -1;
    for (int i = 1; i < argc; i++) {
        if (strncmp(argv[i], "--", 2) != 0)
            return cli_error(SIM_CMD, "unexpected argument '%s' (see --help)", argv[i]);
        if (parse_option(o, argc, argv, &i) != 0)
            return -1;
    }
    return check_opts(o);
}

/* One "tau1,tau2" line, its line ending already removed. */
static int parse_torque_line(const char *line, double tau[2])
{
    for (int k = 0; k < 2; k++) {
        char *end;
        tau[k] = strtod(line, &end);
        if (end == line || !isfinite(tau[k]) || fabs(tau[k]) > SIM_MAX_TORQUE ||
            *end != (k == 0 ? ',' : '\0'))
            return -1;
        line = end + 1;
    }
    return 0;
}

/* Reads n torque pairs from path into tau (2 n doubles): lines of any length, each
 * clean text (fio_text_line: a byte-order mark and CR LF endings are taken). 0, or
 * 2 after the message (a bad file, or one that cannot be read). */
static int read_torques(const char *path, long n, double *tau)
{
    char err[1300], why[160];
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
            if (parse_torque_line(buf, tau + 2 * k) != 0)
                rc = cli_error(SIM_CMD, "--torques: %s:%ld: not 'tau1,tau2' with each in [%g, "
                                        "%g] Nm", path, k + 1, -SIM_MAX_TORQUE, SIM_MAX_TORQUE);
        }
    }
    free(buf);
    fclose(fp);
    return rc;
}

static void print_row(long step, double t, const arm_state_t *st)
{
    double elbow[2], tip[2];
    arm_fk(st->th, elbow, tip);
    printf("%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", step, t, st->th[0], st->thd[0],
           st->th[1], st->thd[1], tip[0], tip[1]);
}

/* Integrates and prints; tau is 2 doubles per step, or NULL for the constant torque. */
static int run(const sim_opts_t *o, const double *tau)
{
    arm_state_t st = o->start;
    rl_event_t ev;
    printf("step,t,theta1,theta1dot,theta2,theta2dot,tip_x,tip_y\n");
    print_row(0, 0.0, &st);
    for (long k = 0; k < o->steps; k++) {
        arm_step(&o->scn, &st, tau != NULL ? tau + 2 * k : o->torque, 1, &ev);
        if (!(isfinite(st.th[0]) && isfinite(st.thd[0]) && isfinite(st.th[1]) &&
              isfinite(st.thd[1]))) {
            fflush(stdout);
            fprintf(stderr, "rlarm %s: step %ld: the state is not finite (the arm spun up "
                            "without bound: smaller --substep or torques); stopped\n",
                    SIM_CMD, k + 1);
            return 1;
        }
        print_row(k + 1, (double)(k + 1) * o->scn.dt, &st);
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
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(sim_usage, stdout);
            return 0;
        }
    }
    if (parse_args(&o, argc, argv) != 0)
        return EXIT_BADARG;
    if (o.file == NULL)
        return run(&o, NULL);
    double *tau = malloc(o.steps > 0 ? (size_t)o.steps * 2 * sizeof *tau : sizeof *tau);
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
