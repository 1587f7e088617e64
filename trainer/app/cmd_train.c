/* cmd_train.c - `rlarm train`: cycles of trials, the cycle log, checkpoints, resume. */
#include <errno.h>
#include <glob.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "app/cli.h"
#include "app/progress.h"
#include "io/clock.h"
#include "io/csv.h"
#include "io/fio.h"
#include "io/scenario_file.h"
#include "io/tables.h"
#include "learn/train.h"
#include "sim/scenario_check.h"

#define CMD "train"
static volatile sig_atomic_t interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    interrupted = 1;
}

typedef struct {
    const char *preset;     /* --preset */
    long seed;              /* --seed */
    long cycles;            /* --cycles: total cycles of the run */
    long trials;            /* --trials per cycle */
    long every;             /* --checkpoint-every */
    long size;              /* --size: table cells, 0 = direct */
    const char *out;        /* --out */
    const char *scenario;   /* --scenario */
    const char *model;      /* --model */
    double sigma_min, sigma_max; /* --sigma-min, --sigma-max */
    int literal, resume, force;  /* --literal, --resume, --force */
} train_opts_t;

static void usage(void)
{
    puts("usage: rlarm train [--preset case1|case2] [--seed N] [--cycles N] [--trials N]\n"
         "                   [--out DIR] [--resume] [--force] [--checkpoint-every N]\n"
         "                   [--size CELLS] [--scenario FILE] [--model paper|rigid]\n"
         "                   [--sigma-min NM] [--sigma-max NM] [--literal]\n"
         "Trains from scratch (or from DIR/checkpoint.bin with --resume) and writes\n"
         "DIR/log.csv as it goes, DIR/checkpoint.bin every few cycles and DIR/tables.bin\n"
         "at the end. Defaults: case2, seed 1, 200 cycles of 5000 trials, DIR\n"
         "runs/<preset>-s<seed>. --literal drops the mu and sigma bounds (the paper as\n"
         "printed; it diverges). An existing run is only replaced with --force.");
}

static int parse(int argc, char **argv, train_opts_t *o)
{
    *o = (train_opts_t){NULL, -1, 200, 0, 5, 0, NULL, NULL, NULL, -1, -1, 0, 0, 0};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        if (!strcmp(a, "--help")) {
            usage();
            exit(0);
        } else if (!strcmp(a, "--resume")) {
            o->resume = 1;
        } else if (!strcmp(a, "--force")) {
            o->force = 1;
        } else if (!strcmp(a, "--literal")) {
            o->literal = 1;
        } else if (!(v = cli_value(CMD, argc, argv, &i))) {
            return -1;
        } else if (!strcmp(a, "--preset")) {
            if (strcmp(v, "case1") != 0 && strcmp(v, "case2") != 0)
                return cli_error(CMD, "--preset: '%s' is not one of case1, case2", v), -1;
            o->preset = v;
        } else if (!strcmp(a, "--seed")) {
            if (cli_long(CMD, "--seed", v, 0, 2147483647L, &o->seed))
                return -1;
        } else if (!strcmp(a, "--cycles")) {
            if (cli_long(CMD, "--cycles", v, 1, 100000, &o->cycles))
                return -1;
        } else if (!strcmp(a, "--trials")) {
            if (cli_long(CMD, "--trials", v, 1, 1000000, &o->trials))
                return -1;
        } else if (!strcmp(a, "--checkpoint-every")) {
            if (cli_long(CMD, "--checkpoint-every", v, 1, 100000, &o->every))
                return -1;
        } else if (!strcmp(a, "--size")) {
            if (cli_long(CMD, "--size", v, 64, RLARM_CMAC_CAPACITY, &o->size))
                return -1;
        } else if (!strcmp(a, "--out")) {
            if (strlen(v) == 0 || strlen(v) > 1000)
                return cli_error(CMD, "--out: a folder name of 1 to 1000 characters"), -1;
            o->out = v;
        } else if (!strcmp(a, "--scenario")) {
            o->scenario = v;
        } else if (!strcmp(a, "--model")) {
            if (strcmp(v, "paper") != 0 && strcmp(v, "rigid") != 0)
                return cli_error(CMD, "--model: '%s' is not one of paper, rigid", v), -1;
            o->model = v;
        } else if (!strcmp(a, "--sigma-min")) {
            if (cli_double(CMD, "--sigma-min", v, 0.01, 100, &o->sigma_min))
                return -1;
        } else if (!strcmp(a, "--sigma-max")) {
            if (cli_double(CMD, "--sigma-max", v, 0.01, 100, &o->sigma_max))
                return -1;
        } else {
            return cli_error(CMD, "unknown option '%s' (see --help)", a), -1;
        }
    }
    return 0;
}

/* Which of the options that change results were given (the parser leaves the
 * others at their "not given" values: NULL, -1, 0). */
typedef struct {
    int preset, seed, trials, size, sigma_min, sigma_max;
} given_t;

/* Note what was given, then fill in the defaults (usage() lists them). */
static given_t apply_defaults(train_opts_t *o)
{
    const given_t g = {o->preset != NULL, o->seed >= 0,       o->trials > 0,
                       o->size > 0,       o->sigma_min > 0,   o->sigma_max > 0};
    if (!g.preset)
        o->preset = "case2";
    if (!g.seed)
        o->seed = 1;
    if (!g.trials)
        o->trials = 5000;
    return g;
}

/* The run's whole state: options, scenario, trainer and where it writes. */
typedef struct {
    train_opts_t o;
    given_t given;
    int lock;       /* the run folder's lock, -1 before it is taken */
    fio_file_t log;
    scenario_t scn;
    preset_t preset;
    trainer_t t;
    tbl_meta_t meta;
    char dir[1024], log_path[1100], ckpt_path[1100], tables_path[1100];
} run_t;

static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];

static int set_paths(run_t *r)
{
    if (r->o.out)
        snprintf(r->dir, sizeof r->dir, "%s", r->o.out);
    else
        snprintf(r->dir, sizeof r->dir, "runs/%s-s%ld", r->o.preset, r->o.seed);
    snprintf(r->log_path, sizeof r->log_path, "%s/log.csv", r->dir);
    snprintf(r->ckpt_path, sizeof r->ckpt_path, "%s/checkpoint.bin", r->dir);
    snprintf(r->tables_path, sizeof r->tables_path, "%s/tables.bin", r->dir);
    return 0;
}

/* mkdir -p */
static int make_dirs(const char *path)
{
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++) {
        const char c = *p;
        if (c == '/' || c == '\0') {
            *p = '\0';
            if (mkdir(buf, 0755) != 0 && errno != EEXIST)
                return -1;
            *p = c;
        }
        if (c == '\0')
            return 0;
    }
}

static void fill_meta(run_t *r, uint32_t kind, uint32_t cycles)
{
    tbl_meta_t *m = &r->meta;
    memset(m, 0, sizeof *m);
    m->kind = kind;
    m->layout = r->t.agent.layout;
    memcpy(m->preset, r->preset.name, sizeof m->preset);
    m->scenario_hash = (uint32_t)scn_hash(&r->scn);
    m->model = (uint32_t)r->scn.model;
    m->dt = (float)r->scn.dt;
    m->torque_max = (float)r->scn.torque_max;
    m->params = r->t.agent.learner.p;
    m->seed = (uint64_t)r->o.seed;
    m->cycles = cycles;
    m->prng = r->t.agent.prng;
    if (kind == TBL_KIND_CHECKPOINT) {
        /* the log is flushed: its crc and bytes are those of the file */
        m->run.trials = (uint32_t)r->o.trials;
        m->run.log_crc = r->log.crc;
        m->run.log_bytes = r->log.bytes;
    }
}

static int save(run_t *r, const char *path, uint32_t kind, uint32_t cycles)
{
    char err[512];
    fill_meta(r, kind, cycles);
    if (tbl_save(path, &r->meta, r->t.agent.learner.w, err, sizeof err) != 0) {
        fprintf(stderr, "rlarm train: %s\n", err);
        return -1;
    }
    return 0;
}

/* Remove the temporary files of tbl_save (NAME.tmp.PID) that a killed run left in
 * the run folder: the files they were to replace are intact (the rename never came). */
static void remove_stale_temps(const char *dir)
{
    char pattern[1100];
    glob_t g;
    snprintf(pattern, sizeof pattern, "%s/*.tmp.*", dir);
    if (glob(pattern, 0, NULL, &g) != 0)
        return;
    for (size_t i = 0; i < g.gl_pathc; i++)
        (void)unlink(g.gl_pathv[i]);
    globfree(&g);
}

/* --force: the old run's files go before the new run writes anything, so that no
 * later --resume or eval can take them for this run's. 0, or -1 after the message. */
static int remove_old_run(const run_t *r)
{
    static const char *const names[] = {"checkpoint.bin", "tables.bin", "eval.csv",
                                        "summary.txt", "log.csv"};
    char path[1200];
    glob_t g;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", r->dir, names[i]);
        if (unlink(path) != 0 && errno != ENOENT)
            return cli_error(CMD, "%s: cannot remove the old run's file: %s", path,
                             strerror(errno)), -1;
    }
    snprintf(path, sizeof path, "%s/trace_*.csv", r->dir);
    if (glob(path, 0, NULL, &g) == 0) {
        for (size_t i = 0; i < g.gl_pathc; i++)
            (void)unlink(g.gl_pathv[i]);
        globfree(&g);
    }
    remove_stale_temps(r->dir);
    if (fio_sync_dir(r->log_path) != 0)
        return cli_error(CMD, "%s: cannot sync: %s", r->dir, strerror(errno)), -1;
    return 0;
}

/* Refuse to replace an existing run without --force. */
static int check_fresh(const run_t *r)
{
    struct stat sb;
    if (!r->o.force && stat(r->log_path, &sb) == 0)
        return cli_error(CMD, "%s exists: use --resume to continue it or --force to replace it",
                         r->log_path), -1;
    return 0;
}

static int setup_new(run_t *r)
{
    if (preset_get(r->o.preset, &r->scn, (uint32_t)r->o.size, &r->preset) != 0)
        return cli_error(CMD, "--size: %ld must be a power of two (64..%u) for hashing",
                         r->o.size, RLARM_CMAC_CAPACITY), -1;
    learner_params_t *p = &r->preset.params;
    if (r->o.sigma_min > 0)
        p->sigma_min = (float)r->o.sigma_min;
    if (r->o.sigma_max > 0)
        p->sigma_max = (float)r->o.sigma_max;
    if (r->o.literal) {
        p->mu_max = (float)INFINITY;
        p->sigma_min = -(float)INFINITY;
        p->sigma_max = (float)INFINITY;
    }
    if (learner_params_check(p) != LEARNER_OK)
        return cli_error(CMD, "--sigma-min/--sigma-max: need sigma-min <= %g <= sigma-max",
                         (double)p->sigma_init), -1;
    if (check_fresh(r) != 0)
        return -1;
    trainer_init(&r->t, &r->scn, &r->preset, weights, (uint64_t)r->o.seed, 1);
    return 0;
}

/* Every option that changes results and was given on a resume must be the
 * checkpoint's: a resume never continues a run under other settings. */
static int check_resume_opts(const run_t *r, const tbl_meta_t *m)
{
    const given_t *g = &r->given;
    const train_opts_t *o = &r->o;
    const learner_params_t *p = &m->params;
    if (g->preset && strcmp(o->preset, m->preset) != 0)
        return cli_error(CMD, "--preset: the checkpoint was trained with %s", m->preset), -1;
    if (g->seed && (uint64_t)o->seed != m->seed)
        return cli_error(CMD, "--seed: the checkpoint was trained with seed %llu",
                         (unsigned long long)m->seed), -1;
    if (g->trials && (uint32_t)o->trials != m->run.trials)
        return cli_error(CMD, "--trials: the checkpoint was trained with %u trials per cycle",
                         m->run.trials), -1;
    if (g->size && (!m->layout.hashed || (uint32_t)o->size != m->layout.size))
        return cli_error(CMD, "--size: the checkpoint's table has %u cells (%s)", m->layout.size,
                         m->layout.hashed ? "hashed" : "direct"), -1;
    if (g->sigma_min && (float)o->sigma_min != p->sigma_min)
        return cli_error(CMD, "--sigma-min: the checkpoint was trained with %g",
                         (double)p->sigma_min), -1;
    if (g->sigma_max && (float)o->sigma_max != p->sigma_max)
        return cli_error(CMD, "--sigma-max: the checkpoint was trained with %g",
                         (double)p->sigma_max), -1;
    if (o->literal && isfinite(p->mu_max))
        return cli_error(CMD, "--literal: the checkpoint was trained with the mu and sigma "
                              "bounds"), -1;
    return 0;
}

/* The checkpoint decides the model (a --model that disagrees is an error), the
 * preset, layout, learning constants, seed and generator; nothing is written
 * before every check passed. */
static int setup_resume(run_t *r, uint32_t *done)
{
    char err[512];
    tbl_meta_t m;
    if (tbl_load(r->ckpt_path, &m, weights, sizeof weights / sizeof weights[0], err,
                 sizeof err) != 0)
        return cli_error(CMD, "%s", err), -1;
    if (m.kind != TBL_KIND_CHECKPOINT)
        return cli_error(CMD, "%s: not a checkpoint (a tables file?)", r->ckpt_path), -1;
    if (r->o.model && (uint32_t)r->scn.model != m.model)
        return cli_error(CMD, "--model: the checkpoint was trained with the %s model",
                         m.model ? "rigid" : "paper"), -1;
    if (check_resume_opts(r, &m) != 0)
        return -1;
    r->scn.model = (arm_model_t)m.model;
    if (m.scenario_hash != (uint32_t)scn_hash(&r->scn))
        return cli_error(CMD, "%s: made for another scenario (hash %08x, this one %08x)",
                         r->ckpt_path, m.scenario_hash, (unsigned)scn_hash(&r->scn)), -1;
    memcpy(r->preset.name, m.preset, sizeof r->preset.name);
    r->preset.layout = m.layout;
    r->preset.params = m.params;
    r->o.seed = (long)m.seed;
    r->o.trials = (long)m.run.trials;
    trainer_init(&r->t, &r->scn, &r->preset, weights, m.seed, 0);
    r->t.agent.prng = m.prng;
    *done = m.cycles;
    /* == --cycles: the run was killed after its last checkpoint, before tables.bin */
    if (m.cycles > (uint32_t)r->o.cycles)
        return cli_error(CMD, "--cycles: the checkpoint already has %u cycles (allowed: at "
                              "least that)", m.cycles), -1;
    remove_stale_temps(r->dir);
    if (csv_log_resume(r->log_path, m.cycles, m.run.log_bytes, m.run.log_crc, &r->log, err,
                       sizeof err) != 0)
        return cli_error(CMD, "%s", err), -1;
    return 0;
}

static int train_loop(run_t *r, uint32_t done)
{
    char err[512];
    const uint32_t total = (uint32_t)r->o.cycles;
    const double t0 = clock_now_s();
    uint64_t steps = 0;
    for (uint32_t c = done + 1; c <= total; c++) {
        train_stats_t s;
        memset(&s, 0, sizeof s);
        const double c0 = clock_now_s();
        trainer_cycle(&r->t, (uint32_t)r->o.trials, &s);
        const double wall = clock_now_s() - c0;
        steps += s.steps;
        if (csv_log_row(&r->log, c, &s, wall, err, sizeof err) != 0)
            return cli_error(CMD, "%s", err), 1;
        const double el = clock_now_s() - t0;
        progress_show("%s cycle %u/%u  successes %u  collisions %u  timeouts %u  %.2f Msteps/s",
                      r->preset.name, c, total, s.successes, s.obstacle_hits + s.limit_hits,
                      s.timeouts, el > 0 ? (double)steps / el * 1e-6 : 0.0);
        const int last = c == total;
        if (c % (uint32_t)r->o.every == 0 || last || interrupted) {
            if (fio_flush(&r->log, 1, err, sizeof err) != 0)
                return cli_error(CMD, "%s", err), 1;
            if (save(r, r->ckpt_path, TBL_KIND_CHECKPOINT, c) != 0)
                return 1;
        }
        if (interrupted && !last) {
            progress_done();
            fprintf(stderr, "rlarm train: interrupted after cycle %u; checkpoint %s written, "
                            "continue with --resume\n", c, r->ckpt_path);
            return 130;
        }
    }
    progress_done();
    return save(r, r->tables_path, TBL_KIND_TABLES, total) ? 1 : 0;
}

/* Check, lock the run folder, and open the log: nothing is written before every
 * check of the options has passed, and nothing at all without the lock. 0, or the
 * exit code after the message. */
static int open_run(run_t *r, uint32_t *done)
{
    char err[512];
    struct stat sb;
    if (r->o.resume) {
        /* no folder: the missing checkpoint is the message */
        if (stat(r->dir, &sb) == 0 && (r->lock = fio_lock_dir(r->dir, err, sizeof err)) < 0)
            return cli_error(CMD, "%s", err);
        return setup_resume(r, done) ? EXIT_BADARG : 0;
    }
    if (setup_new(r))
        return EXIT_BADARG;
    if (make_dirs(r->dir) != 0)
        return cli_error(CMD, "%s: cannot create: %s", r->dir, strerror(errno)), 1;
    if ((r->lock = fio_lock_dir(r->dir, err, sizeof err)) < 0)
        return cli_error(CMD, "%s", err);
    /* again under the lock: another run may have started meanwhile */
    if (check_fresh(r) != 0)
        return EXIT_BADARG;
    if (remove_old_run(r) != 0)
        return 1;
    if (csv_log_create(&r->log, r->log_path, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err), 1;
    return 0;
}

static int train_run(run_t *r);

int cmd_train(int argc, char **argv)
{
    static run_t r;
    memset(&r, 0, sizeof r);
    r.log.fd = -1;
    r.lock = -1;
    if (parse(argc, argv, &r.o) != 0)
        return EXIT_BADARG;
    const int rc = train_run(&r);
    fio_abort(&r.log); /* closes the log if a failure left it open */
    fio_unlock(r.lock);
    return rc;
}

static int train_run(run_t *r)
{
    char err[512];
    uint32_t done = 0;
    r->given = apply_defaults(&r->o);
    scn_default(&r->scn);
    if (r->o.scenario && scn_load(&r->scn, r->o.scenario, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    if (r->o.model)
        r->scn.model = strcmp(r->o.model, "rigid") ? ARM_MODEL_PAPER : ARM_MODEL_RIGID;
    if (scn_validate(&r->scn, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    set_paths(r);
    int rc = open_run(r, &done);
    if (rc != 0)
        return rc;
    if (done == (uint32_t)r->o.cycles) /* all trained: the tables are the checkpoint's state */
        return save(r, r->tables_path, TBL_KIND_TABLES, done) ? 1 : 0;
    signal(SIGINT, on_sigint);
    rc = train_loop(r, done);
    signal(SIGINT, SIG_DFL);
    if (fio_commit(&r->log, err, sizeof err) != 0 && rc == 0)
        return cli_error(CMD, "%s", err), 1;
    return rc;
}
