/* pil.c - `rlarm pil`: the controller of firmware/ctrl in closed loop with the host
 * arm, on the host alone or processor-in-the-loop (the firmware under qemu).
 *
 * The host reference runs ctrl_step (the same source the firmware compiles) on
 * descriptor tables built here from the tables file: float32 copied, or int16
 * quantized by ctrl_quantize_i16 exactly as tools/rlarm_export.py does. With
 * --firmware, qemu (--machine: mps2-an386, netduinoplus2, virt) runs the image, its UART on qemu's
 * stdio (our pipes); every control step the host sends the state as the hex of
 * its float bits ("S x0 x1 x2 x3", two more words per further joint), the firmware
 * answers "T tau0 tau1 flags" (a torque word per joint, then the flags),
 * the host integrates. Goal builds (build/rlarm-goal) run the goal evaluation set's
 * (start, D) pairs: whenever a pair's destination changes, the host controller
 * gets it by ctrl_set_dest and the firmware by "D dx dy" (the float D of the
 * trainer's goal inputs). Start by start, outcome, steps and every torque's bits must
 * equal the host reference's; any difference fails the command (exit 1).
 */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "app/evalset.h"
#include "app/pil_learn.h"
#include "io/clock.h"
#include "io/core_status.h"
#include "io/ctab.h"
#include "io/path.h"
#include "io/pil_link.h"
#include "io/scenario_file.h"
#include "io/tables.h"
#include "learn/eval.h"
#include "learn/train.h"
#include "rlarm_ctrl.h"

#define CMD "pil"

static evalset_t set;
static eval_result_t host_res[EVAL_MAX_STARTS];

/* The host policy: ctrl_step, every torque's bits recorded (or compared). */
typedef struct {
    ctrl_instance_t ctrl;  /* the host controller */
    uint32_t *rec;         /* PIL_WORDS words per step: the torques' bits, flags */
    int max_steps;         /* room per start */
    int start;             /* current start */
    int step;              /* current step */
    pil_link_t link;       /* PIL: the firmware under qemu */
    long mismatches;       /* steps whose torques or flags differ */
    long steps_checked;    /* steps compared */
#if RLARM_GOAL_INPUTS > 0
    float fw_dest[2];      /* the destination the firmware has, when fw_has_dest */
    int fw_has_dest;
#endif
} pil_ctx_t;

#if RLARM_GOAL_INPUTS > 0
/* The trial's destination as the trainer's goal inputs take it (float), 1 when it is
 * not have[0..1] (or have_it is 0): the controller must be told. */
static int dest_changed(const double dest[2], const float have[2], int have_it, float d[2])
{
    d[0] = (float)dest[0];
    d[1] = (float)dest[1];
    return !have_it || rlarm_f2u(d[0]) != rlarm_f2u(have[0]) || rlarm_f2u(d[1]) != rlarm_f2u(have[1]);
}
#endif

static int host_policy(void *vctx, const arm_state_t *s, const double dest[2],
                       double tau[RLARM_JOINTS], double *v)
{
    pil_ctx_t *c = vctx;
    float x[RLARM_INPUTS], t[RLARM_JOINTS];
#if RLARM_GOAL_INPUTS > 0
    float d[2];
    if (dest_changed(dest, c->ctrl.dest, (int)c->ctrl.have_dest, d) &&
        ctrl_set_dest(&c->ctrl, d) != CTRL_OK)
        return cli_fail(CMD, 3, "start %d: ctrl_set_dest refused D = (%g, %g)", c->start,
                        (double)d[0], (double)d[1]);
#else
    (void)dest;
#endif
    trainer_input(s, x);
    const uint32_t flags = ctrl_step(&c->ctrl, x, t);
    if (c->step < c->max_steps) {
        uint32_t *r = c->rec + ((size_t)c->start * (size_t)c->max_steps + (size_t)c->step) *
                                   (size_t)PIL_WORDS;
        for (int j = 0; j < RLARM_JOINTS; j++)
            r[j] = rlarm_f2u(t[j]);
        r[RLARM_JOINTS] = flags;
    }
    c->step++;
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = t[j];
    if (v)
        *v = 0.0;
    return 0;
}

static int pil_policy(void *vctx, const arm_state_t *s, const double dest[2],
                      double tau[RLARM_JOINTS], double *v)
{
    pil_ctx_t *c = vctx;
    float x[RLARM_INPUTS];
    char line[128];
    uint32_t tf[PIL_WORDS];
#if RLARM_GOAL_INPUTS > 0
    float d[2];
    if (dest_changed(dest, c->fw_dest, c->fw_has_dest, d)) {
        const int drc = pil_link_dest(&c->link, d);
        if (drc != PIL_OK)
            return cli_fail(CMD, 3, "start %d: the firmware's destination: %s", c->start,
                            pil_strerror(drc));
        c->fw_dest[0] = d[0];
        c->fw_dest[1] = d[1];
        c->fw_has_dest = 1;
    }
#else
    (void)dest;
#endif
    trainer_input(s, x);
    const int rc = pil_link_step(&c->link, x, tf, line, sizeof line);
    if (rc == PIL_E_SILENT)
        return cli_fail(CMD, 3, "start %d step %d: %s", c->start, c->step, pil_strerror(rc));
    if (rc != PIL_OK)
        return cli_fail(CMD, 3, "start %d step %d: %s: '%s'", c->start, c->step,
                        pil_strerror(rc), line);
    if (c->step < c->max_steps) {
        const uint32_t *r =
            c->rec + ((size_t)c->start * (size_t)c->max_steps + (size_t)c->step) *
                         (size_t)PIL_WORDS;
        c->steps_checked++;
        if (memcmp(r, tf, sizeof tf) != 0) {
            if (c->mismatches < 5) {
                char where[64];
                snprintf(where, sizeof where, "start %d step %d", c->start, c->step);
                pil_mismatch_print(CMD, where, r, tf);
            }
            c->mismatches++;
        }
    }
    c->step++;
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = rlarm_u2f(tf[j]);
    if (v)
        *v = 0.0;
    return 0;
}

/* Options as parsed. */
typedef struct {
    const char *tables, *elf, *qemu, *scenario; /* --tables, --firmware, --qemu, --scenario */
    int format;                                 /* --format: index in formats[] */
    int csv;                                    /* --csv */
    int machine;                                /* --machine: index in pil_machines */
    uint32_t starts;                            /* --starts: the first N starts only */
    uint32_t learn;                             /* --learn: trials of on-line learning, or 0 */
    const char *adapt;                          /* --adapt: the scenario the arm learns on */
} pil_opts_t;

/* Table formats, indexed by CTRL_FMT_F32, CTRL_FMT_I16, CTRL_FMT_I8. */
static const char *const formats[] = {"f32", "i16", "i8", NULL};

#define O(f) offsetof(pil_opts_t, f)
static const cli_opt_t pil_opts[] = {
    {"--tables", CLI_STRING, "FILE", O(tables), 0, IO_NAME_MAX, 0, NULL, NULL, 0,
     "trained tables (default runs/last/tables.bin)"},
    {"--format", CLI_ENUM, NULL, O(format), 0, 0, 0, formats, NULL, 0,
     "the controller's tables: float32, int16 or int8 quantized (default f32)"},
    {"--firmware", CLI_STRING, "ELF", O(elf), 0, IO_NAME_MAX, 0, NULL, NULL, 0,
     "also run ELF under qemu in closed loop: processor in the loop"},
    {"--qemu", CLI_STRING, "PATH", O(qemu), 0, IO_NAME_MAX, 0, NULL, NULL, 0,
     "the qemu to run (default qemu-system-arm)"},
    {"--machine", CLI_ENUM, NULL, O(machine), 0, 0, 0, pil_machines, "--firmware", 0,
     "qemu's board for the image: MPS2 AN386, STM32F405, RISC-V virt (default mps2-an386)"},
    {"--starts", CLI_UINT, "N", O(starts), 1, EVAL_MAX_STARTS, 0, NULL, NULL, 0,
     "only the first N starts of the fixed set (a shorter fixed run; default all)"},
    {"--csv", CLI_FLAG, NULL, O(csv), 0, 0, 0, NULL, NULL, 0,
     "print one row: size_cells,flash_bytes,format,successes,collisions,timeouts,starts"},
    {"--scenario", CLI_STRING, "FILE", O(scenario), 0, IO_NAME_MAX, 0, NULL, NULL, 0,
     "the scenario the tables were trained for (default: the built-in one)"},
    {"--learn", CLI_UINT, "N", O(learn), 1, 1000000, 0, NULL, NULL, 0,
     "instead: N trials of on-line learning from the tables (host; with --firmware a learn image)"},
    {"--adapt", CLI_STRING, "FILE", O(adapt), 0, IO_NAME_MAX, 0, NULL, "--learn", 0,
     "the scenario the arm learns on with --learn (default: the tables' own)"},
};
#undef O

const cli_cmd_t cli_pil = {
    CMD, "the firmware's controller in closed loop (host, or qemu: PIL)",
    "Evaluates the controller (firmware/ctrl, greedy tau = mu(x)) with the tables in\n"
    "float32, int16 or int8 from the fixed start set, on the host. With --firmware, also runs\n"
    "ELF under qemu (-M --machine) in closed loop and requires the same outcome, steps\n"
    "and torque bits at every start. --csv's flash_bytes: the mu tables, one per joint.\n"
    "--learn N runs ctrl_learn_step over N trials instead (rlarm_ctrl.h), from random\n"
    "starts, printing the outcomes per 100 trials; with --firmware (a learn image) every\n"
    "torque and the final weights must equal the host's.",
    pil_opts, sizeof pil_opts / sizeof pil_opts[0], cmd_pil};

int cmd_pil(int argc, char **argv)
{
    pil_opts_t o = {"runs/last/tables.bin", NULL, "qemu-system-arm", NULL, 0, 0, 0,
                    EVAL_MAX_STARTS, 0, NULL};
    const int prc = cli_parse(&cli_pil, argc, argv, &o, NULL);
    if (prc != 0)
        return cli_exit(prc);
    const char *tables = o.tables, *format = formats[o.format], *elf = o.elf, *qemu = o.qemu;
    const char *scn_path = o.scenario;
    const int csv = o.csv;
    /* the fixed start set, no random starts */
    if (evalset_open(&set, CMD, tables, scn_path, 0, 1ul) != 0)
        return EXIT_BADARG;
    const scenario_t *scn = &set.scn;
    const tbl_meta_t *meta = &set.meta;
    const float *weights = set.w;
    const eval_start_t *starts = set.starts;
    const int n = set.n < (int)o.starts ? set.n : (int)o.starts;
    if (o.learn) {
        if (RLARM_GOAL_INPUTS > 0) /* pil_learn's episodes have no destination to give */
            return cli_error(CMD, "--learn: not in a goal build (the destination is an input)");
        static scenario_t arm;
        char err[512];
        arm = *scn;
        if (o.adapt && scn_load(&arm, o.adapt, err, sizeof err) != 0)
            return cli_error(CMD, "%s", err);
        const pil_learn_t l = {CMD,         tables, meta, weights, &arm, (int)o.learn, 100, 1ul,
                               elf,         qemu,   o.machine};
        return pil_learn(&l);
    }

    /* The descriptor, as the exporter writes it into the header. */
    static ctab_t ct;
    const uint32_t size = meta->layout.size;
    ctab_build(&ct, &meta->layout, weights, meta->dt, (uint32_t)o.format, CTAB_MU);
#if RLARM_GOAL_INPUTS > 0
    ctab_set_goal(&ct, &meta->goal);
#endif
    const ctrl_tables_t *tab = &ct.tab;
    static pil_ctx_t ctx;
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    const int rc = ctrl_init(&ctx.ctrl, tab, &lim);
    if (rc == CTRL_E_LAYOUT) {
        /* ctrl_init keeps only "layout": ask the CMAC itself for the cause */
        cmac_layout_t L;
        const int crc = cmac_layout_init(&L, tab->lo, tab->width, tab->q, tab->size);
        return cli_error(CMD, "%s: ctrl_init refused the tables: %s: %s", tables,
                         ctrl_status_name(rc), cmac_status_name(crc));
    }
    if (rc != CTRL_OK)
        return cli_error(CMD, "%s: ctrl_init refused the tables: %s", tables,
                         ctrl_status_name(rc));

    ctx.max_steps = scn->max_steps;
    ctx.rec = calloc((size_t)n * (size_t)scn->max_steps * (size_t)PIL_WORDS, sizeof *ctx.rec);
    if (!ctx.rec)
        return cli_fail(CMD, 1, "out of memory");

    /* Host reference; for float tables also the trainer's greedy evaluation. */
    int greedy_same = 0;
    long faults = 0;
    eval_greedy_t g = {&meta->layout, weights, &meta->goal};
    for (int i = 0; i < n; i++) {
        ctrl_reset(&ctx.ctrl);
        ctx.start = i;
        ctx.step = 0;
        eval_run(scn, &starts[i], host_policy, &ctx, NULL, NULL, &host_res[i]);
        faults += (long)ctx.ctrl.faults;
        eval_result_t gr;
        eval_run(scn, &starts[i], eval_greedy, &g, NULL, NULL, &gr);
        greedy_same += gr.outcome == host_res[i].outcome && gr.steps == host_res[i].steps;
    }
    eval_tally_t hc;
    eval_tally(starts, host_res, n, 0, &hc);
    if (csv) {
        printf("%u,%u,%s,%d,%d,%d,%d\n", (unsigned)size, (unsigned)(size * (unsigned)RLARM_JOINTS * (tab->format == CTRL_FMT_F32 ? 4u : tab->format == CTRL_FMT_I16 ? 2u : 1u)),
               format, hc.success, hc.collision, hc.timeout, n);
        free(ctx.rec);
        return 0;
    }
    printf("pil %s: %s, %u cells%s: host controller over %d starts: success %d, collision %d, "
           "timeout %d; faulted steps %ld; same outcome and steps as `rlarm eval` at %d/%d\n",
           format, tables, (unsigned)size, meta->layout.hashed ? " (hashed)" : "", n, hc.success,
           hc.collision, hc.timeout, faults, greedy_same, n);
    if (!elf) {
        free(ctx.rec);
        return 0;
    }

    /* Processor in the loop. */
    const int src = pil_link_start(&ctx.link, qemu, o.machine, elf);
    if (src != PIL_OK)
        return cli_fail(CMD, 1, "cannot start %s: %s", qemu, pil_strerror(src));
    char line[256];
    int bad = 0;
    uint32_t crc = 0;
    pil_banner_t bn;
    const int brc = pil_link_banner(&ctx.link, &bn, line, sizeof line);
    if (brc == PIL_E_SILENT) {
        cli_error(CMD, "%s: no banner from the firmware (is %s runnable?): %s", elf, qemu,
                  pil_strerror(brc));
        bad = 1;
    } else if (brc != PIL_OK) {
        cli_error(CMD, "%s: unexpected banner '%s': %s", elf, line, pil_strerror(brc));
        bad = 1;
    } else if (pil_file_crc(tables, &crc) != 0 || bn.crc != crc ||
               bn.layout_id != pil_layout_id(&meta->layout, &meta->goal) || bn.format != tab->format ||
               bn.size != size) {
        cli_error(CMD, "%s was built from other tables or format (banner '%s'; %s: crc %08x "
                  "layout %08x format %u)",
                  elf, line, tables, (unsigned)crc, (unsigned)pil_layout_id(&meta->layout, &meta->goal),
                  (unsigned)tab->format);
        bad = 1;
    }
    int same_outcome = 0, same_steps = 0;
    const double t0 = clock_now_s();
    for (int i = 0; i < n && !bad; i++) {
        eval_result_t r;
        const int rrc = pil_link_reset(&ctx.link);
        if (rrc != PIL_OK) {
            cli_error(CMD, "firmware did not reset at start %d: %s", i, pil_strerror(rrc));
            bad = 1;
            break;
        }
        ctx.start = i;
        ctx.step = 0;
        if (eval_run(scn, &starts[i], pil_policy, &ctx, NULL, NULL, &r) != 0) {
            bad = 1;
            break;
        }
        const int so = r.outcome == host_res[i].outcome, ss = r.steps == host_res[i].steps;
        same_outcome += so;
        same_steps += ss;
        if ((!so || !ss) && same_outcome + 5 > i)
            fprintf(stderr, "rlarm pil: %s: host %s in %d steps, firmware %s in %d steps\n",
                    starts[i].name, eval_outcome_name(host_res[i].outcome), host_res[i].steps,
                    eval_outcome_name(r.outcome), r.steps);
    }
    const double wall = clock_now_s() - t0;
    const int exit_ok = pil_link_stop(&ctx.link);
    const int ok = !bad && same_outcome == n && same_steps == n && ctx.mismatches == 0 && exit_ok;
    printf("pil %s: firmware %s under %s: outcome equal %d/%d, steps equal %d/%d, torques and "
           "flags bit-equal at %ld/%ld steps, qemu exit %s; %.1f us per step round trip\n",
           format, elf, qemu, same_outcome, n, same_steps, n, ctx.steps_checked - ctx.mismatches,
           ctx.steps_checked, exit_ok ? "0" : "FAILED",
           ctx.steps_checked ? 1e6 * wall / (double)ctx.steps_checked : 0.0);
    printf("pil %s: %s\n", format, ok ? "PASS" : "FAIL");
    free(ctx.rec);
    return ok ? 0 : 1;
}
