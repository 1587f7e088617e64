/* cmd_eval.c - `rlarm eval`: the greedy policy from the fixed start set, and the
 * summary beside the paper's figures. */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "io/csv.h"
#include "io/tables.h"
#include "learn/eval.h"

#define CMD "eval"

static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static eval_start_t starts[EVAL_MAX_STARTS];
static eval_result_t results[EVAL_MAX_STARTS];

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

/* --trace: "all", or comma-separated names of starts. 0, or -1 after printing the
 * error. */
static int check_trace(const char *list, const eval_start_t *st, int n)
{
    if (!strcmp(list, "all"))
        return 0;
    for (const char *p = list;;) {
        const char *c = strchr(p, ',');
        const size_t len = c ? (size_t)(c - p) : strlen(p);
        int found = 0;
        for (int i = 0; i < n && !found; i++)
            found = strlen(st[i].name) == len && !strncmp(p, st[i].name, len);
        if (!found)
            return cli_error(CMD, "--trace: '%.*s' is not a start (allowed: all, motion1, "
                                  "motion2, gridNNN, randNNNN; comma-separated)",
                             (int)(len < 40 ? len : 40), p);
        if (!c)
            return 0;
        p = c + 1;
    }
}

/* Counts over the starts with a given label (or all). */
typedef struct {
    int n, success, collision, timeout;
    double steps, speed, change; /* sums over successes */
} tally_t;

static void tally(const eval_start_t *st, const eval_result_t *res, int n, int only_reachable,
                  tally_t *t)
{
    memset(t, 0, sizeof *t);
    for (int i = 0; i < n; i++) {
        if (only_reachable && st[i].label != CS_REACHABLE)
            continue;
        t->n++;
        if (res[i].outcome == RL_EV_SUCCESS) {
            t->success++;
            t->steps += res[i].steps;
            t->speed += res[i].arrival_speed;
            t->change += res[i].torque_change;
        } else if (res[i].outcome == RL_EV_NONE) {
            t->timeout++;
        } else {
            t->collision++;
        }
    }
}

static void print_tally(FILE *f, const char *what, const tally_t *t)
{
    const double n = t->n ? t->n : 1;
    fprintf(f, "%-16s %5d starts  success %6.2f%%  collision %6.2f%%  timeout %6.2f%%", what,
            t->n, 100.0 * t->success / n, 100.0 * t->collision / n, 100.0 * t->timeout / n);
    if (t->success)
        fprintf(f, "  mean steps %.1f  arrival speed %.2f rad/s  torque change %.2f Nm/step",
                t->steps / t->success, t->speed / t->success, t->change / t->success);
    fputc('\n', f);
}

/* The first 5 fields of a log row (cycle, successes, collisions, timeouts, steps):
 * each a whole number, comma-terminated. 0, or -1 for a malformed row. */
static int log_fields(const char *line, double v[5])
{
    const char *p = line;
    for (int k = 0; k < 5; k++) {
        char *end;
        errno = 0;
        const unsigned long long x = strtoull(p, &end, 10);
        if (end == p || *end != ',' || errno != 0 || *p == '-')
            return -1;
        v[k] = (double)x;
        p = end + 1;
    }
    return 0;
}

/* Training figures of DIR/log.csv beside the paper's (PAPER-NOTES). The plateau is
 * the mean over the last quarter of the cycles; it is "reached" at the first cycle
 * whose 5-cycle trailing mean of successes is within 5% of it. */
static void print_log_summary(FILE *f, const char *dir, const char *preset)
{
    char path[1100], line[512];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *in = fopen(path, "r");
    if (!in)
        return;
    static double succ[100001], coll[100001], steps[100001];
    int n = 0;
    if (fgets(line, sizeof line, in)) {
        while (n < 100000 && fgets(line, sizeof line, in)) {
            double v[5];
            if (log_fields(line, v) != 0)
                break;
            succ[n] = v[1];
            coll[n] = v[2];
            steps[n] = v[4];
            n++;
        }
    }
    fclose(in);
    if (n == 0)
        return;
    const int from = n - (n + 3) / 4;
    double ps = 0, pc = 0;
    for (int i = from; i < n; i++) {
        ps += succ[i];
        pc += coll[i];
    }
    ps /= n - from;
    pc /= n - from;
    int reached = n, best = 0;
    for (int i = 0; i < n; i++) {
        if (succ[i] > succ[best])
            best = i;
        double m = 0;
        const int lo = i >= 4 ? i - 4 : 0;
        for (int j = lo; j <= i; j++)
            m += succ[j];
        if (reached == n && m / (i - lo + 1) >= 0.95 * ps)
            reached = i + 1;
    }
    const int c200 = n >= 200 ? 199 : n - 1;
    const int is1 = !strcmp(preset, "case1");
    fprintf(f, "\ntraining (%d cycles of 5000 trials)     ours                  paper (%s)\n", n,
            is1 ? "Case 1" : "Case 2");
    fprintf(f, "plateau successes / collisions    %7.0f / %-7.0f        %s\n", ps, pc,
            is1 ? "~3000 / ~1600" : "~4100 / ~700");
    fprintf(f, "plateau reached after             %7d cycles             ~60 cycles\n",
            reached);
    fprintf(f, "best cycle: successes, collisions %4d: %.0f, %-8.0f      %s\n", best + 1,
            succ[best], coll[best], is1 ? "114: 3461, 1473" : "113: 4394, 369");
    fprintf(f, "steps per trial at cycle %-4d     %7.1f                   %s\n", c200 + 1,
            steps[c200] / 5000.0, is1 ? "~20" : "~23");
}

/* Options as parsed. */
typedef struct {
    const char *tables, *out, *trace, *scenario; /* --tables, --out, --trace, --scenario */
    long n_random, seed;                         /* --random, --seed */
    int summary;                                 /* --summary */
} eval_opts_t;

#define O(f) offsetof(eval_opts_t, f)
static const cli_opt_t eval_opts[] = {
    {"--tables", CLI_STRING, "FILE", O(tables), 0, 4096, 0, NULL, NULL, 0,
     "trained tables or a checkpoint (default runs/last/tables.bin)"},
    {"--out", CLI_STRING, "DIR", O(out), 0, 1000, 0, NULL, NULL, 0,
     "write DIR/eval.csv, DIR/summary.txt and the traces there"},
    {"--random", CLI_INT, "N", O(n_random), 0, EVAL_MAX_STARTS - 500, 0, NULL, NULL, 0,
     "random starts besides the fixed set (default 0)"},
    {"--seed", CLI_INT, "N", O(seed), 0, 2147483647.0, 0, NULL, NULL, 0,
     "seed of the random starts (default 1)"},
    {"--trace", CLI_STRING, "NAME,NAME...|all", O(trace), 0, 4096, 0, NULL, "--out", 0,
     "starts to write DIR/trace_<start>.csv for (default motion1,motion2)"},
    {"--scenario", CLI_STRING, "FILE", O(scenario), 0, 4096, 0, NULL, NULL, 0,
     "the scenario the tables were trained for (default: the built-in one)"},
    {"--summary", CLI_FLAG, NULL, O(summary), 0, 0, 0, NULL, "--out", 0,
     "add the training figures of DIR/log.csv beside the paper's"},
};
#undef O

const cli_cmd_t cli_eval = {
    CMD, "evaluate trained tables from the fixed start set",
    "Runs the greedy policy (mu, no sampling) of the tables from the fixed start set\n"
    "(and N random starts) and prints the rates.",
    eval_opts, sizeof eval_opts / sizeof eval_opts[0], cmd_eval};

int cmd_eval(int argc, char **argv)
{
    eval_opts_t o = {"runs/last/tables.bin", NULL, NULL, NULL, 0, 1, 0};
    const int prc = cli_parse(&cli_eval, argc, argv, &o, NULL);
    if (prc != 0)
        return cli_exit(prc);
    const char *tables = o.tables, *out = o.out, *trace = o.trace, *scn_path = o.scenario;
    const long n_random = o.n_random, seed = o.seed;
    const int summary = o.summary;
    static scenario_t scn;
    static cspace_t map;
    tbl_meta_t meta;
    char err[512];
    if (tbl_open(tables, scn_path, &scn, &meta, weights, sizeof weights / sizeof weights[0], err,
                 sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    if (out && !trace)
        trace = "motion1,motion2"; /* Section 8.4's two motions, for the figures */
    cspace_build(&map, &scn);
    const int n = eval_starts(&scn, &map, (int)n_random, (unsigned long)seed, starts,
                              EVAL_MAX_STARTS);
    if (trace && check_trace(trace, starts, n) != 0)
        return EXIT_BADARG;
    eval_greedy_t g = {&meta.layout, weights};
    for (int i = 0; i < n; i++) {
        FILE *tf = NULL;
        if (out && listed(trace, starts[i].name)) {
            char path[1100];
            snprintf(path, sizeof path, "%s/trace_%s.csv", out, starts[i].name);
            if (!(tf = fopen(path, "w")))
                return cli_fail(CMD, 1, "%s: cannot write: %s", path, strerror(errno));
            fputs(csv_trace_header, tf);
        }
        eval_run(&scn, &starts[i], eval_greedy, &g, tf ? csv_trace_row : NULL, tf, &results[i]);
        if (tf && fclose(tf) != 0)
            return cli_fail(CMD, 1, "trace: write failed");
    }
    if (out && csv_eval_write(out, starts, results, n, err, sizeof err) != 0)
        return cli_fail(CMD, 1, "%s", err);
    tally_t reach, all;
    tally(starts, results, n, 1, &reach);
    tally(starts, results, n, 0, &all);
    char spath[1100];
    FILE *sf = NULL;
    if (out) {
        snprintf(spath, sizeof spath, "%s/summary.txt", out);
        sf = fopen(spath, "w");
    }
    for (FILE *f = stdout; f; f = (f == stdout ? sf : NULL)) {
        fprintf(f, "%s, seed %llu, %u cycles, %s model, %u cells%s: greedy evaluation\n",
                meta.preset, (unsigned long long)meta.seed, meta.cycles,
                arm_model_name[meta.model], meta.layout.size,
                meta.layout.hashed ? " (hashed)" : "");
        print_tally(f, "reachable starts", &reach);
        print_tally(f, "all starts", &all);
        if (summary)
            print_log_summary(f, out, meta.preset);
    }
    if (sf)
        fclose(sf);
    return 0;
}
