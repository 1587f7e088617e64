/* cmd_eval.c - `rlarm eval`: the greedy policy from the fixed start set, and the
 * summary beside the paper's figures. */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "app/evalset.h"
#include "app/report.h"
#include "io/csv.h"
#include "io/fio.h"
#include "io/path.h"
#include "io/tables.h"
#include "learn/eval.h"
#include "learn/train.h"

#define CMD "eval"

static evalset_t set;
static eval_result_t results[EVAL_MAX_STARTS];
static summary_cycle_t cycles[TRAIN_MAX_CYCLES];

/* Is name in the comma-separated list (or the list "all")? */
static int listed(const char *list, const char *name)
{
    if (!list)
        return 0;
    if (!strcmp(list, "all"))
        return 1;
    const size_t n = strlen(name);
    for (const char *p = list; *p;) {
        const char *c = strchr(p, ',');
        const size_t len = c ? (size_t)(c - p) : strlen(p);
        if (len == n && !strncmp(p, name, n))
            return 1;
        p += len + (c != NULL);
    }
    return 0;
}

/* Is the name p[0..len) one of the n starts? */
static int listed_start(const eval_start_t *st, int n, const char *p, size_t len)
{
    for (int i = 0; i < n; i++)
        if (strlen(st[i].name) == len && !strncmp(p, st[i].name, len))
            return 1;
    return 0;
}

/* --trace: "all", or comma-separated names of starts. 0, or -1 after printing the
 * error. */
static int check_trace(const char *list, const eval_start_t *st, int n)
{
    if (!strcmp(list, "all"))
        return 0;
    for (const char *p = list;;) {
        const char *c = strchr(p, ',');
        const size_t len = c ? (size_t)(c - p) : strlen(p);
        if (!listed_start(st, n, p, len))
            return cli_error(CMD, "--trace: '%.*s' is not a start (allowed: all, motion1, "
                                  "motion2, gridNNN, randNNNN; comma-separated)",
                             (int)(len < 40 ? len : 40), p);
        if (!c)
            return 0;
        p = c + 1;
    }
}

/* Options as parsed. */
typedef struct {
    const char *tables, *out, *trace, *scenario; /* --tables, --out, --trace, --scenario */
    long n_random, seed;                         /* --random, --seed */
    int summary;                                 /* --summary */
    double dest[2];                              /* --dest */
    long jump;                                   /* --jump (goal build) */
    int dest_given;                              /* 1 when --dest was given */
} eval_opts_t;

#if RLARM_GOAL_INPUTS > 0
#define EVAL_ABOUT                                                                          \
    "\nbuild/rlarm-goal: the goal set of (start, D) pairs, 1000 random pairs (drawn as\n"  \
    "in training, seed 3) and a grid of destinations, each labelled by the map of its D."
#else
#define EVAL_ABOUT ""
#endif

#define O(f) offsetof(eval_opts_t, f)
static const cli_opt_t eval_opts[] = {
    {"--tables", CLI_STRING, "FILE", O(tables), 0, IO_NAME_MAX, 0, NULL, NULL, 0,
     "trained tables or a checkpoint (default runs/last/tables.bin)"},
    {"--out", CLI_STRING, "DIR", O(out), 0, IO_DIR_MAX, 0, NULL, NULL, 0,
     "write DIR/eval.csv, DIR/summary.txt and the traces there"},
    {"--random", CLI_INT, "N", O(n_random), 0, EVAL_MAX_STARTS - 500, 0, NULL, NULL, 0,
     "random starts besides the fixed set (default 0)"},
    {"--seed", CLI_INT, "N", O(seed), 0, 2147483647.0, 0, NULL, NULL, 0,
     "seed of the random starts (default 1)"},
    {"--trace", CLI_STRING, "NAME,NAME...|all", O(trace), 0, IO_NAME_MAX, 0, NULL, "--out", 0,
     "starts to write DIR/trace_<start>.csv for (default motion1,motion2)"},
    {"--scenario", CLI_STRING, "FILE", O(scenario), 0, IO_NAME_MAX, 0, NULL, NULL, 0,
     "the scenario the tables were trained for (default: the built-in one)"},
    {"--summary", CLI_FLAG, NULL, O(summary), 0, 0, 0, NULL, "--out", 0,
     "add the training figures of DIR/log.csv beside the paper's (as `rlarm summary`)"},
    {"--dest", CLI_DOUBLES, "X,Y", O(dest), -1, 1, 2, NULL, NULL, 0,
     "evaluate at destination (X, Y), m, instead of the scenario's (goal build: instead "
     "of the goal set)"},
#if RLARM_GOAL_INPUTS > 0
    {"--jump", CLI_INT, "STEP", O(jump), 1, 1000000, 0, NULL, NULL, 0,
     "the goal set's random pairs with a destination that jumps at step STEP"},
#endif
};
#undef O

const cli_cmd_t cli_eval = {
    CMD, "evaluate trained tables from the fixed start set",
    "Runs the greedy policy (mu, no sampling) of the tables from the fixed start set\n"
    "(and N random starts) and prints the rates." EVAL_ABOUT,
    eval_opts, sizeof eval_opts / sizeof eval_opts[0], cmd_eval};

/* The default trace list with --out: Section 8.4's two motions, for the figures,
 * each only when the scenario allows it as a start (a note says which is left out). */
static const char *default_traces(const eval_start_t *st, int n, char *buf, size_t len)
{
    static const char *const motions[] = {"motion1", "motion2"};
    buf[0] = '\0';
    for (int m = 0; m < 2; m++) {
        if (listed_start(st, n, motions[m], strlen(motions[m])))
            snprintf(buf + strlen(buf), len - strlen(buf), "%s%s", buf[0] ? "," : "", motions[m]);
        else
            fprintf(stderr, "rlarm %s: note: %s is not a start of this scenario (not "
                            "collision-free, or at the destination): no trace of it\n",
                    CMD, motions[m]);
    }
    return buf[0] ? buf : NULL;
}

/* One trace file DIR/trace_NAME.csv, written atomically. 0, or 1 after the message. */
static int run_traced(const char *out, const scenario_t *scn, const eval_start_t *st,
                      eval_greedy_t *g, eval_result_t *res)
{
    static fio_file_t tf;
    char path[IO_PATH_MAX], err[IO_PATH_MAX + 200];
    snprintf(path, sizeof path, "%s/trace_%s.csv", out, st->name);
    if (fio_open(&tf, path, FIO_ATOMIC, err, sizeof err) != 0)
        return cli_fail(CMD, 1, "%s", err);
    fio_put(&tf, csv_trace_header, strlen(csv_trace_header));
    csv_trace_t tc = {&tf, scn};
    eval_run(scn, st, eval_greedy, g, csv_trace_row, &tc, res);
    if (fio_commit(&tf, err, sizeof err) != 0)
        return cli_fail(CMD, 1, "%s", err);
    return 0;
}

/* The moving destination's figures: of the pairs whose arm reached the final D, the
 * steps after the jump (also in seconds). */
static void jump_text(FILE *f, const eval_start_t *st, const eval_result_t *res, int n, int jump,
                      double dt)
{
    int reached = 0, reach_n = 0, before = 0;
    double after = 0.0;
    for (int i = 0; i < n; i++) {
        if (st[i].label != CS_REACHABLE)
            continue;
        reach_n++;
        if (res[i].outcome == RL_EV_SUCCESS) {
            reached++;
            after += res[i].steps - jump;
        } else if (res[i].outcome != RL_EV_NONE && res[i].steps <= jump) {
            before++; /* a collision while the first D held */
        }
    }
    fprintf(f, "after the jump at step %d: %d of %d reachable pairs reach the final D, "
               "mean %.1f steps (%.2f s) after the jump; %d collided before the jump\n",
            jump, reached, reach_n, reached ? after / reached : 0.0,
            reached ? after / reached * dt : 0.0, before);
}

/* Everything after the options and the lock: load, evaluate, write DIR's files
 * (each atomically), print the rates. */
static int eval_run_all(const eval_opts_t *o)
{
    const char *out = o->out, *trace = o->trace;
    if (o->dest_given && o->jump)
        return cli_error(CMD, "--jump: not with --dest (the jumps are the goal set's)");
    if (RLARM_GOAL_INPUTS > 0 && !o->dest_given && o->n_random)
        return cli_error(CMD, "--random: the goal set is fixed (allowed: with --dest only)");
    if (evalset_open_task(&set, CMD, o->tables, o->scenario, (int)o->n_random,
                          (unsigned long)o->seed, o->dest_given ? o->dest : NULL,
                          (int)o->jump) != 0)
        return EXIT_BADARG;
    if (o->jump >= set.scn.max_steps)
        return cli_error(CMD, "--jump: %ld (allowed: 1 to max_steps - 1 = %d)", o->jump,
                         set.scn.max_steps - 1);
    const scenario_t *scn = &set.scn;
    const tbl_meta_t *meta = &set.meta;
    const eval_start_t *starts = set.starts;
    const int n = set.n;
    char err[IO_PATH_MAX + 200], dflt[32];
    const int goal_set = RLARM_GOAL_INPUTS > 0 && !o->dest_given; /* pairs, no motions */
    if (out && !trace && !goal_set)
        trace = default_traces(starts, n, dflt, sizeof dflt);
    if (trace && check_trace(trace, starts, n) != 0)
        return EXIT_BADARG;
    eval_greedy_t g = {&meta->layout, set.w, &meta->goal};
    for (int i = 0; i < n; i++) {
        if (out && listed(trace, starts[i].name)) {
            if (run_traced(out, scn, &starts[i], &g, &results[i]) != 0)
                return 1;
        } else {
            eval_run(scn, &starts[i], eval_greedy, &g, NULL, NULL, &results[i]);
        }
    }
    if (out && csv_eval_write(out, starts, results, n, err, sizeof err) != 0)
        return cli_fail(CMD, 1, "%s", err);
    report_t rep = {0};
    rep.dir = out;
    rep.preset = meta->preset;
    rep.unit = goal_set ? "pairs" : NULL;
    report_set_eval(&rep, starts, results, set.n_pairs);
    if (o->summary && report_read_log(&rep, cycles, TRAIN_MAX_CYCLES, err, sizeof err) != 0)
        return cli_fail(CMD, 1, "%s", err);
    /* The text once in memory: stdout and DIR/summary.txt get the same bytes. */
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return cli_fail(CMD, 1, "out of memory");
    fprintf(f, "%s, seed %llu, %u cycles, %s model, %u cells%s: greedy evaluation\n",
            meta->preset, (unsigned long long)meta->seed, meta->cycles,
            arm_model_name[meta->model], meta->layout.size,
            meta->layout.hashed ? " (hashed)" : "");
    if (goal_set)
        fprintf(f, "%s: %d random (start, D) pairs\n",
                o->jump ? "moving destination (from the next pair's D)" : "goal set",
                set.n_pairs);
    else if (o->dest_given)
        fprintf(f, "at destination (%g, %g)\n", o->dest[0], o->dest[1]);
    report_eval_text(f, &rep);
    if (goal_set && o->jump)
        jump_text(f, starts, results, set.n_pairs, (int)o->jump, set.scn.dt);
    if (goal_set && set.n > set.n_pairs) {
        report_t grid = rep;
        grid.unit = "grid pairs";
        report_set_eval(&grid, starts + set.n_pairs, results + set.n_pairs, set.n - set.n_pairs);
        fprintf(f, "destination grid: %d destinations x %d starts\n",
                (set.n - set.n_pairs) / EVAL_GOAL_GRID_STARTS, EVAL_GOAL_GRID_STARTS);
        report_eval_text(f, &grid);
    }
    if (o->summary)
        report_curve_text(f, &rep);
    int rc = fclose(f) != 0 ? cli_fail(CMD, 1, "out of memory") : 0;
    if (rc == 0 && (fwrite(text, 1, len, stdout) != len || fflush(stdout) != 0))
        rc = cli_fail(CMD, 1, "stdout: cannot write: %s", strerror(errno));
    if (rc == 0 && out) {
        char spath[IO_PATH_MAX];
        snprintf(spath, sizeof spath, "%s/summary.txt", out);
        if (fio_write_file(spath, text, len, err, sizeof err) != 0)
            rc = cli_fail(CMD, 1, "%s", err);
    }
    free(text);
    return rc;
}

int cmd_eval(int argc, char **argv)
{
    eval_opts_t o = {"runs/last/tables.bin", NULL, NULL, NULL, 0, 1, 0, {0.0, 0.0}, 0, 0};
    unsigned long given = 0;
    const int prc = cli_parse(&cli_eval, argc, argv, &o, &given);
    if (prc != 0)
        return cli_exit(prc);
    o.dest_given = cli_given(&cli_eval, given, "--dest");
    char err[IO_PATH_MAX + 200];
    const int lock = o.out ? fio_lock_dir(o.out, err, sizeof err) : -1;
    if (o.out && lock < 0)
        return cli_error(CMD, "%s", err);
    const int rc = eval_run_all(&o);
    fio_unlock(lock);
    return rc;
}
