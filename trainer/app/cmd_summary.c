/* cmd_summary.c - `rlarm summary`: a run's figures beside the paper's, as text or
 * as JSON for the Python tools (one definition: learn/summary.h). */
#include <stddef.h>
#include <stdio.h>
#include <unistd.h>

#include "app/cli.h"
#include "app/report.h"
#include "io/csv.h"
#include "io/path.h"
#include "io/tables.h"
#include "learn/train.h"

#define CMD "summary"

typedef struct {
    const char *run; /* --run */
    int json;        /* --json */
} summary_opts_t;

static const cli_opt_t summary_opts[] = {
    {"--run", CLI_STRING, "DIR", offsetof(summary_opts_t, run), 0, IO_DIR_MAX, 0, NULL, NULL, 0,
     "the run folder: DIR/log.csv, and DIR/eval.csv if it was evaluated (default runs/last)"},
    {"--json", CLI_FLAG, NULL, offsetof(summary_opts_t, json), 0, 0, 0, NULL, NULL, 0,
     "print one JSON object instead of the text (for tools/summary.py)"},
};

const cli_cmd_t cli_summary = {
    CMD, "print a run's figures beside the paper's",
    "Prints the learning-curve figures of DIR/log.csv (plateau, reached, best cycle,\n"
    "steps per trial; definitions in the README) and, when DIR/eval.csv exists, the\n"
    "evaluation's rates, beside the paper's figures for the preset of DIR/tables.bin\n"
    "(or DIR/checkpoint.bin).",
    summary_opts, sizeof summary_opts / sizeof summary_opts[0], cmd_summary};

static summary_cycle_t cycles[TRAIN_MAX_CYCLES];
static eval_start_t starts[EVAL_MAX_STARTS];
static eval_result_t results[EVAL_MAX_STARTS];
static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];

int cmd_summary(int argc, char **argv)
{
    summary_opts_t o = {"runs/last", 0};
    const int prc = cli_parse(&cli_summary, argc, argv, &o, NULL);
    if (prc != 0)
        return cli_exit(prc);
    report_t r = {0};
    char err[512], path[IO_PATH_MAX];
    r.dir = o.run;
    if (report_read_log(&r, cycles, TRAIN_MAX_CYCLES, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    /* The preset is the tables' (a run still training has only its checkpoint). */
    static tbl_meta_t meta;
    static const char *const files[2] = {"tables.bin", "checkpoint.bin"};
    for (int k = 0; k < 2 && !r.preset; k++) {
        snprintf(path, sizeof path, "%s/%s", o.run, files[k]);
        if (access(path, F_OK) != 0)
            continue;
        if (tbl_load(path, &meta, weights, sizeof weights / sizeof weights[0], err,
                     sizeof err) != 0)
            return cli_error(CMD, "%s", err);
        r.preset = meta.preset;
    }
    snprintf(path, sizeof path, "%s/eval.csv", o.run);
    if (access(path, F_OK) == 0) {
        int n = 0;
        if (csv_eval_read(path, starts, results, EVAL_MAX_STARTS, &n, err, sizeof err) != 0)
            return cli_error(CMD, "%s", err);
        report_set_eval(&r, starts, results, n);
    }
    if (o.json) {
        report_json(stdout, &r);
        return 0;
    }
    printf("%s%s\n", o.run, r.preset ? "" : " (no tables: preset unknown)");
    if (r.has_eval)
        report_eval_text(stdout, &r);
    report_curve_text(stdout, &r);
    return 0;
}
