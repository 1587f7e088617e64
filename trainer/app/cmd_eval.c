/* cmd_eval.c - `rlarm eval`: the greedy policy from the fixed start set, and the
 * summary beside the paper's figures. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "io/csv.h"
#include "io/fio.h"
#include "io/tables.h"
#include "learn/eval.h"

#define CMD "eval"

static void usage(void)
{
    puts("usage: rlarm eval [--tables FILE] [--out DIR] [--random N] [--seed N]\n"
         "                  [--trace NAME,NAME...|all] [--scenario FILE] [--summary]\n"
         "Runs the greedy policy (mu, no sampling) of FILE (default runs/last/tables.bin)\n"
         "from the fixed start set (and N random starts) and prints the rates. With --out,\n"
         "writes DIR/eval.csv, DIR/trace_<start>.csv (motion1 and motion2 unless --trace\n"
         "says otherwise) and DIR/summary.txt. --summary adds the training log's figures\n"
         "(DIR/log.csv) beside the paper's.");
}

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

/* Is the name p[0..len) one of the n starts? */
static int listed_start(const eval_start_t *st, int n, const char *p, size_t len)
{
    for (int i = 0; i < n; i++)
        if (strlen(st[i].name) == len && !strncmp(p, st[i].name, len))
            return 1;
    return 0;
}

/* --trace: "all", or comma-separated names of starts; needs --out. 0, or -1 after
 * printing the error. */
static int check_trace(const char *list, const char *out, const eval_start_t *st, int n)
{
    if (!out)
        return cli_error(CMD, "--trace: needs --out DIR (the traces are files there)"), -1;
    if (!strcmp(list, "all"))
        return 0;
    for (const char *p = list;;) {
        const char *c = strchr(p, ',');
        const size_t len = c ? (size_t)(c - p) : strlen(p);
        if (!listed_start(st, n, p, len))
            return cli_error(CMD, "--trace: '%.*s' is not a start (allowed: all, motion1, "
                                  "motion2, gridNNN, randNNNN; comma-separated)",
                             (int)(len < 40 ? len : 40), p), -1;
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
    char err[512];
    FILE *in = fio_open_read(path, "r", err, sizeof err);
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
    char path[1100], err[1300];
    snprintf(path, sizeof path, "%s/trace_%s.csv", out, st->name);
    if (fio_open(&tf, path, FIO_ATOMIC, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err), 1;
    fio_put(&tf, csv_trace_header, strlen(csv_trace_header));
    eval_run(scn, st, eval_greedy, g, csv_trace_row, &tf, res);
    if (fio_commit(&tf, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err), 1;
    return 0;
}

/* Everything after the options and the lock: load, evaluate, write DIR's files
 * (each atomically), print the rates. */
static int eval_run_all(const char *tables, const char *out, const char *trace,
                        const char *scn_path, long n_random, long seed, int summary)
{
    static scenario_t scn;
    static cspace_t map;
    tbl_meta_t meta;
    char err[1300], dflt[32];
    if (tbl_open(tables, scn_path, &scn, &meta, weights, sizeof weights / sizeof weights[0], err,
                 sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    cspace_build(&map, &scn);
    const int n = eval_starts(&scn, &map, (int)n_random, (unsigned long)seed, starts,
                              EVAL_MAX_STARTS);
    if (out && !trace)
        trace = default_traces(starts, n, dflt, sizeof dflt);
    if (trace && check_trace(trace, out, starts, n) != 0)
        return EXIT_BADARG;
    eval_greedy_t g = {&meta.layout, weights};
    for (int i = 0; i < n; i++) {
        if (out && listed(trace, starts[i].name)) {
            if (run_traced(out, &scn, &starts[i], &g, &results[i]) != 0)
                return 1;
        } else {
            eval_run(&scn, &starts[i], eval_greedy, &g, NULL, NULL, &results[i]);
        }
    }
    if (out && csv_eval_write(out, starts, results, n, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err), 1;
    tally_t reach, all;
    tally(starts, results, n, 1, &reach);
    tally(starts, results, n, 0, &all);
    /* The text once in memory: stdout and DIR/summary.txt get the same bytes. */
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return cli_error(CMD, "out of memory"), 1;
    fprintf(f, "%s, seed %llu, %u cycles, %s model, %u cells%s: greedy evaluation\n",
            meta.preset, (unsigned long long)meta.seed, meta.cycles,
            meta.model ? "rigid" : "paper", meta.layout.size,
            meta.layout.hashed ? " (hashed)" : "");
    print_tally(f, "reachable starts", &reach);
    print_tally(f, "all starts", &all);
    if (summary && out)
        print_log_summary(f, out, meta.preset);
    int rc = fclose(f) != 0 ? (cli_error(CMD, "out of memory"), 1) : 0;
    if (rc == 0 && (fwrite(text, 1, len, stdout) != len || fflush(stdout) != 0))
        rc = (cli_error(CMD, "stdout: cannot write: %s", strerror(errno)), 1);
    if (rc == 0 && out) {
        char spath[1100];
        snprintf(spath, sizeof spath, "%s/summary.txt", out);
        if (fio_write_file(spath, text, len, err, sizeof err) != 0)
            rc = (cli_error(CMD, "%s", err), 1);
    }
    free(text);
    return rc;
}

int cmd_eval(int argc, char **argv)
{
    const char *tables = "runs/last/tables.bin", *out = NULL, *trace = NULL, *scn_path = NULL;
    long n_random = 0, seed = 1;
    int summary = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        if (!strcmp(a, "--help")) {
            usage();
            return 0;
        } else if (!strcmp(a, "--summary")) {
            summary = 1;
        } else if (!(v = cli_value(CMD, argc, argv, &i))) {
            return EXIT_BADARG;
        } else if (!strcmp(a, "--tables")) {
            tables = v;
        } else if (!strcmp(a, "--out")) {
            if (strlen(v) == 0 || strlen(v) > 1000)
                return cli_error(CMD, "--out: a folder name of 1 to 1000 characters");
            out = v;
        } else if (!strcmp(a, "--trace")) {
            trace = v;
        } else if (!strcmp(a, "--scenario")) {
            scn_path = v;
        } else if (!strcmp(a, "--random")) {
            if (cli_long(CMD, "--random", v, 0, EVAL_MAX_STARTS - 500, &n_random))
                return EXIT_BADARG;
        } else if (!strcmp(a, "--seed")) {
            if (cli_long(CMD, "--seed", v, 0, 2147483647L, &seed))
                return EXIT_BADARG;
        } else {
            return cli_error(CMD, "unknown option '%s' (see --help)", a);
        }
    }
    char err[1300];
    const int lock = out ? fio_lock_dir(out, err, sizeof err) : -1;
    if (out && lock < 0)
        return cli_error(CMD, "%s", err);
    const int rc = eval_run_all(tables, out, trace, scn_path, n_random, seed, summary);
    fio_unlock(lock);
    return rc;
}
