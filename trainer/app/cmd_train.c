/* cmd_train.c - `rlarm train`: cycles of trials, the cycle log, checkpoints, resume. */
#include <errno.h>
#include <glob.h>
#include <math.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "app/cli.h"
#include "app/progress.h"
#include "io/clock.h"
#include "io/core_status.h"
#include "io/csv.h"
#include "io/fio.h"
#include "io/path.h"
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
    int preset;                 /* --preset: index in presets[] */
    long seed;                  /* --seed */
    uint32_t cycles;            /* --cycles: total cycles of the run */
    uint32_t trials;            /* --trials per cycle */
    uint32_t every;             /* --checkpoint-every */
    uint32_t size;              /* --size: table cells, 0 = direct */
    const char *out;            /* --out */
    const char *scenario;       /* --scenario */
    int model;                  /* --model: arm_model_t, -1 when not given */
    double sigma_min, sigma_max; /* --sigma-min, --sigma-max; -1 when not given */
    int literal, resume, force;  /* --literal, --resume, --force */
    int goal_enc;               /* --goal-enc: GOAL_ENC_* (goal build) */
    uint32_t goal_q;            /* --goal-q: elements per goal input (goal build) */
} train_opts_t;

/* The presets of learn/train.h's preset_get for this build's arm, and the default's
 * index: build/rlarm3 (three joints) has only the three-link one. */
#if RLARM_GOAL_INPUTS > 0
static const char *const presets[] = {PRESET_GOAL, NULL};
#define PRESET_DEFAULT 0
#define PRESET_HELP "(default " PRESET_GOAL ")"
#define PRESET_ABOUT                                                                        \
    "\nbuild/rlarm-goal (the destination as input, Section 9.2): --preset goal, each\n"      \
    "trial to a destination drawn from the free workspace (the scenario's goal_margin),\n"  \
    "direct in 186624 cells (hashed into 262144 with more goal elements) unless --size\n" \
    "says otherwise."
#define CYCLES_DEFAULT PRESET_GOAL_CYCLES
#define CYCLES_HELP "cycles of the whole run (default 600)"
/* --goal-enc's names, indexed by GOAL_ENC_* */
static const char *const goal_encs[] = {"error", "abs", NULL};
#elif RLARM_JOINTS == 2
static const char *const presets[] = {"case1", "case2", NULL};
#define PRESET_DEFAULT 1
#define PRESET_HELP "(default case2; case2-3link: build/rlarm3; goal: build/rlarm-goal)"
#define PRESET_ABOUT ""
#else
static const char *const presets[] = {PRESET_3LINK, NULL};
#define PRESET_DEFAULT 0
#define PRESET_HELP "(default " PRESET_3LINK ")"
#define PRESET_ABOUT                                                                        \
    "\nbuild/rlarm3 (three links): --preset " PRESET_3LINK ", hashed into 262144 cells\n"  \
    "unless --size says otherwise; the scenario's model is rigid."
#endif
#ifndef CYCLES_DEFAULT
#define CYCLES_DEFAULT 200u
#define CYCLES_HELP "cycles of the whole run (default 200)"
#endif

#define O(f) offsetof(train_opts_t, f)
static const cli_opt_t train_opts[] = {
    {"--preset", CLI_ENUM, NULL, O(preset), 0, 0, 0, presets, NULL, 0,
     "CMAC layout and learning constants of Section 8.1 " PRESET_HELP},
    {"--seed", CLI_INT, "N", O(seed), 0, 2147483647.0, 0, NULL, NULL, 0, "seed (default 1)"},
    {"--cycles", CLI_UINT, "N", O(cycles), 1, 100000, 0, NULL, NULL, 0, CYCLES_HELP},
    {"--trials", CLI_UINT, "N", O(trials), 1, 1000000, 0, NULL, NULL, 0,
     "trials per cycle (default 5000)"},
    {"--out", CLI_STRING, "DIR", O(out), 0, IO_DIR_MAX, 0, NULL, NULL, 0,
     "the run folder (default runs/<preset>-s<seed>)"},
    {"--resume", CLI_FLAG, NULL, O(resume), 0, 0, 0, NULL, NULL, 0,
     "continue from DIR/checkpoint.bin up to --cycles (options given must be its)"},
    {"--force", CLI_FLAG, NULL, O(force), 0, 0, 0, NULL, NULL, 0, "replace an existing run"},
    {"--checkpoint-every", CLI_UINT, "N", O(every), 1, 100000, 0, NULL, NULL, 0,
     "cycles between checkpoints (default 5)"},
    {"--size", CLI_UINT, "CELLS", O(size), 64, RLARM_CMAC_CAPACITY, 0, NULL, NULL, 0,
     "hash into CELLS cells, a power of two (default: direct, no hashing)"},
    {"--scenario", CLI_STRING, "FILE", O(scenario), 0, IO_NAME_MAX, 0, NULL, NULL, 0,
     "the scenario file (default: the built-in scenario)"},
    {"--model", CLI_ENUM, NULL, O(model), 0, 0, 0, arm_model_name, NULL, 0,
     "dynamics (default: the scenario's, paper)"},
    {"--sigma-min", CLI_DOUBLE, "NM", O(sigma_min), 0.01, 100, 0, NULL, NULL, 0,
     "lower bound of the exploration sigma (default: the preset's)"},
    {"--sigma-max", CLI_DOUBLE, "NM", O(sigma_max), 0.01, 100, 0, NULL, NULL, 0,
     "upper bound of the exploration sigma (default: the preset's)"},
    {"--literal", CLI_FLAG, NULL, O(literal), 0, 0, 0, NULL, NULL, 0,
     "drop the mu and sigma bounds: the paper as printed (it diverges)"},
#if RLARM_GOAL_INPUTS > 0
    {"--goal-enc", CLI_ENUM, NULL, O(goal_enc), 0, 0, 0, goal_encs, NULL, 0,
     "goal inputs: the error D - tip, or the destination D (default error)"},
    {"--goal-q", CLI_UINT, "N", O(goal_q), 1, PRESET_GOAL_MAX_Q, 0, NULL, NULL, 0,
     "elements per goal input over 0.96 m (default 3)"},
#endif
};
#undef O

const cli_cmd_t cli_train = {
    CMD, "train a preset (case1, case2) and write log, checkpoints, tables",
    "Trains from scratch (or from DIR/checkpoint.bin with --resume) and writes\n"
    "DIR/log.csv as it goes, DIR/checkpoint.bin every few cycles and DIR/tables.bin\n"
    "at the end. An existing run is only replaced with --force." PRESET_ABOUT,
    train_opts, sizeof train_opts / sizeof train_opts[0], cmd_train};

/* Which of the options that change results were given (a resume compares only
 * those with the checkpoint; the others keep their defaults). */
typedef struct {
    int preset, seed, trials, size, sigma_min, sigma_max, goal_enc, goal_q;
} given_t;

/* given_t of cli_parse's bits. */
static given_t given_of(unsigned long bits)
{
    const cli_cmd_t *c = &cli_train;
    const given_t g = {cli_given(c, bits, "--preset"),    cli_given(c, bits, "--seed"),
                       cli_given(c, bits, "--trials"),    cli_given(c, bits, "--size"),
                       cli_given(c, bits, "--sigma-min"), cli_given(c, bits, "--sigma-max"),
                       cli_given(c, bits, "--goal-enc"),  cli_given(c, bits, "--goal-q")};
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
    char dir[IO_DIR_MAX + 1], log_path[IO_PATH_MAX], ckpt_path[IO_PATH_MAX], tables_path[IO_PATH_MAX];
} run_t;

static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];

static int set_paths(run_t *r)
{
    if (r->o.out)
        snprintf(r->dir, sizeof r->dir, "%s", r->o.out);
    else
        snprintf(r->dir, sizeof r->dir, "runs/%s-s%ld", presets[r->o.preset], r->o.seed);
    snprintf(r->log_path, sizeof r->log_path, "%s/log.csv", r->dir);
    snprintf(r->ckpt_path, sizeof r->ckpt_path, "%s/checkpoint.bin", r->dir);
    snprintf(r->tables_path, sizeof r->tables_path, "%s/tables.bin", r->dir);
    return 0;
}

/* mkdir -p */
static int make_dirs(const char *path)
{
    char buf[IO_PATH_MAX];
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
    m->goal = r->preset.goal;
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
    char pattern[IO_PATH_MAX];
    glob_t g;
    snprintf(pattern, sizeof pattern, "%s/*.tmp.*", dir);
    if (glob(pattern, 0, NULL, &g) != 0)
        return;
    for (size_t i = 0; i < g.gl_pathc; i++)
        (void)unlink(g.gl_pathv[i]);
    globfree(&g);
}

/* --force: the old run's files go before the new run writes anything, so that no
 * later --resume or eval can take them for this run's. 0, or non-zero after the message. */
static int remove_old_run(const run_t *r)
{
    static const char *const names[] = {"checkpoint.bin", "tables.bin", "eval.csv",
                                        "summary.txt", "log.csv"};
    char path[IO_PATH_MAX];
    glob_t g;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", r->dir, names[i]);
        if (unlink(path) != 0 && errno != ENOENT)
            return cli_error(CMD, "%s: cannot remove the old run's file: %s", path,
                             strerror(errno));
    }
    snprintf(path, sizeof path, "%s/trace_*.csv", r->dir);
    if (glob(path, 0, NULL, &g) == 0) {
        for (size_t i = 0; i < g.gl_pathc; i++)
            (void)unlink(g.gl_pathv[i]);
        globfree(&g);
    }
    remove_stale_temps(r->dir);
    if (fio_sync_dir(r->log_path) != 0)
        return cli_error(CMD, "%s: cannot sync: %s", r->dir, strerror(errno));
    return 0;
}

/* Refuse to replace an existing run without --force. */
static int check_fresh(const run_t *r)
{
    struct stat sb;
    if (!r->o.force && stat(r->log_path, &sb) == 0)
        return cli_error(CMD, "%s exists: use --resume to continue it or --force to replace it",
                         r->log_path);
    return 0;
}

static int setup_new(run_t *r)
{
    if (preset_get(presets[r->o.preset], &r->scn, r->o.size, &r->preset) != 0)
        return cli_error(CMD, "--size: %u must be a power of two (64..%u) for hashing",
                         (unsigned)r->o.size, RLARM_CMAC_CAPACITY);
#if RLARM_GOAL_INPUTS > 0
    if (preset_goal_inputs(&r->preset, (uint32_t)r->o.goal_enc, r->o.goal_q, r->o.size) != 0)
        return cli_error(CMD, "--size: %u must be a power of two (64..%u) for hashing",
                         (unsigned)r->o.size, RLARM_CMAC_CAPACITY);
#endif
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
    const int prc = learner_params_check(p);
    if (prc != LEARNER_OK)
        return cli_error(CMD, "--sigma-min/--sigma-max: need sigma-min <= %g <= sigma-max: %s",
                         (double)p->sigma_init, learner_status_name(prc));
    if (check_fresh(r) != 0)
        return EXIT_BADARG;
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
    if (g->preset && strcmp(presets[o->preset], m->preset) != 0)
        return cli_error(CMD, "--preset: the checkpoint was trained with %s", m->preset);
    if (g->seed && (uint64_t)o->seed != m->seed)
        return cli_error(CMD, "--seed: the checkpoint was trained with seed %llu",
                         (unsigned long long)m->seed);
    if (g->trials && o->trials != m->run.trials)
        return cli_error(CMD, "--trials: the checkpoint was trained with %u trials per cycle",
                         m->run.trials);
    if (g->size && (!m->layout.hashed || o->size != m->layout.size))
        return cli_error(CMD, "--size: the checkpoint's table has %u cells (%s)", m->layout.size,
                         m->layout.hashed ? "hashed" : "direct");
    if (g->sigma_min && (float)o->sigma_min != p->sigma_min)
        return cli_error(CMD, "--sigma-min: the checkpoint was trained with %g",
                         (double)p->sigma_min);
    if (g->sigma_max && (float)o->sigma_max != p->sigma_max)
        return cli_error(CMD, "--sigma-max: the checkpoint was trained with %g",
                         (double)p->sigma_max);
#if RLARM_GOAL_INPUTS > 0
    if (g->goal_enc && (uint32_t)o->goal_enc != m->goal.enc)
        return cli_error(CMD, "--goal-enc: the checkpoint was trained with %s",
                         goal_encs[m->goal.enc]);
    if (g->goal_q && o->goal_q != m->layout.q[RLARM_STATE])
        return cli_error(CMD, "--goal-q: the checkpoint was trained with %u",
                         (unsigned)m->layout.q[RLARM_STATE]);
#endif
    if (o->literal && isfinite(p->mu_max))
        return cli_error(CMD, "--literal: the checkpoint was trained with the mu and sigma "
                              "bounds");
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
        return cli_error(CMD, "%s", err);
    if (m.kind != TBL_KIND_CHECKPOINT)
        return cli_error(CMD, "%s: not a checkpoint (a tables file?)", r->ckpt_path);
    if (r->o.model >= 0 && (uint32_t)r->scn.model != m.model)
        return cli_error(CMD, "--model: the checkpoint was trained with the %s model",
                         arm_model_name[m.model]);
    if (check_resume_opts(r, &m) != 0)
        return EXIT_BADARG;
    r->scn.model = (arm_model_t)m.model;
    if (m.scenario_hash != (uint32_t)scn_hash(&r->scn))
        return cli_error(CMD, "%s: made for another scenario (hash %08x, this one %08x)",
                         r->ckpt_path, m.scenario_hash, (unsigned)scn_hash(&r->scn));
    memcpy(r->preset.name, m.preset, sizeof r->preset.name);
    r->preset.layout = m.layout;
    r->preset.params = m.params;
    r->preset.goal = m.goal;
    r->o.seed = (long)m.seed;
    r->o.trials = m.run.trials;
    trainer_init(&r->t, &r->scn, &r->preset, weights, m.seed, 0);
    r->t.agent.prng = m.prng;
    *done = m.cycles;
    /* == --cycles: the run was killed after its last checkpoint, before tables.bin */
    if (m.cycles > r->o.cycles)
        return cli_error(CMD, "--cycles: the checkpoint already has %u cycles (allowed: at "
                              "least that)", m.cycles);
    remove_stale_temps(r->dir);
    if (csv_log_resume(r->log_path, m.cycles, m.run.log_bytes, m.run.log_crc, &r->log, err,
                       sizeof err) != 0)
        return cli_error(CMD, "%s", err);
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
            return cli_fail(CMD, 1, "%s", err);
        const double el = clock_now_s() - t0;
        progress_show("%s cycle %u/%u  successes %u  collisions %u  timeouts %u  %.2f Msteps/s",
                      r->preset.name, c, total, s.successes, s.obstacle_hits + s.limit_hits,
                      s.timeouts, el > 0 ? (double)steps / el * 1e-6 : 0.0);
        const int last = c == total;
        if (c % (uint32_t)r->o.every == 0 || last || interrupted) {
            if (fio_flush(&r->log, 1, err, sizeof err) != 0)
                return cli_fail(CMD, 1, "%s", err);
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
        return cli_fail(CMD, 1, "%s: cannot create: %s", r->dir, strerror(errno));
    if ((r->lock = fio_lock_dir(r->dir, err, sizeof err)) < 0)
        return cli_error(CMD, "%s", err);
    /* again under the lock: another run may have started meanwhile */
    if (check_fresh(r) != 0)
        return EXIT_BADARG;
    if (remove_old_run(r) != 0)
        return 1;
    if (csv_log_create(&r->log, r->log_path, err, sizeof err) != 0)
        return cli_fail(CMD, 1, "%s", err);
    return 0;
}

static int train_run(run_t *r);

int cmd_train(int argc, char **argv)
{
    static run_t r;
    memset(&r, 0, sizeof r);
    r.o = (train_opts_t){PRESET_DEFAULT, 1, CYCLES_DEFAULT, TRAIN_CYCLE_TRIALS, 5, 0, NULL, NULL,
                         -1, -1, -1, 0, 0, 0, GOAL_ENC_ERROR, PRESET_GOAL_Q};
#if RLARM_GOAL_INPUTS == 0
    /* the goal preset is another build's: say which, not only what this one has */
    for (int i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], "--preset") == 0 && strcmp(argv[i + 1], PRESET_GOAL) == 0)
            return cli_error(CMD, "--preset: goal (the destination as input) is build/rlarm-goal's "
                                  "preset (make build/rlarm-goal; allowed here: %s)",
                             RLARM_JOINTS == 2 ? "case1, case2" : PRESET_3LINK);
#endif
    r.log.fd = -1;
    r.lock = -1;
    unsigned long given = 0;
    const int prc = cli_parse(&cli_train, argc, argv, &r.o, &given);
    if (prc != 0)
        return cli_exit(prc);
    r.given = given_of(given);
    const int rc = train_run(&r);
    fio_abort(&r.log); /* closes the log if a failure left it open */
    fio_unlock(r.lock);
    return rc;
}

static int train_run(run_t *r)
{
    char err[IO_PATH_MAX + 200];
    uint32_t done = 0;
    if (scn_open(&r->scn, r->o.scenario, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    if (r->o.model >= 0)
        r->scn.model = (arm_model_t)r->o.model;
    if (scn_validate(&r->scn, err, sizeof err) != 0)
        return cli_error(CMD, "%s", err);
    set_paths(r);
    int rc = open_run(r, &done);
    if (rc != 0)
        return rc;
    if (done == r->o.cycles) /* all trained: the tables are the checkpoint's state */
        return save(r, r->tables_path, TBL_KIND_TABLES, done) ? 1 : 0;
    signal(SIGINT, on_sigint);
    rc = train_loop(r, done);
    signal(SIGINT, SIG_DFL);
    if (fio_commit(&r->log, err, sizeof err) != 0 && rc == 0)
        return cli_fail(CMD, 1, "%s", err);
    return rc;
}
