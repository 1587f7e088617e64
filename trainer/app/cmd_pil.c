/* pil.c - `rlarm pil`: the controller of firmware/ctrl in closed loop with the host
 * arm, on the host alone or processor-in-the-loop (the firmware under qemu).
 *
 * The host reference runs ctrl_step (the same source the firmware compiles) on
 * descriptor tables built here from the tables file: float32 copied, or int16
 * quantized by ctrl_quantize_i16 exactly as tools/rlarm_export.py does. With
 * --firmware, qemu-system-arm -M mps2-an386 runs the image, its UART0 on qemu's
 * stdio (our pipes); every control step the host sends the state as the hex of
 * its float bits ("S x0 x1 x2 x3"), the firmware answers "T tau0 tau1 flags",
 * the host integrates. Start by start, outcome, steps and every torque's bits must
 * equal the host reference's; any difference fails the command (exit 1).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "io/clock.h"
#include "io/ctab.h"
#include "io/pil_link.h"
#include "io/tables.h"
#include "learn/eval.h"
#include "learn/train.h"
#include "rlarm_ctrl.h"

#define CMD "pil"

static void usage(void)
{
    puts("usage: rlarm pil [--tables FILE] [--format f32|i16] [--firmware ELF] [--qemu PATH]\n"
         "                 [--csv] [--scenario FILE]\n"
         "Evaluates the controller (firmware/ctrl, greedy tau = mu(x)) with FILE's tables\n"
         "(default runs/last/tables.bin) in float32 or int16 from the fixed start set, on\n"
         "the host. With --firmware, also runs ELF under qemu-system-arm -M mps2-an386 in\n"
         "closed loop and requires the same outcome, steps and torque bits at every start.\n"
         "--csv prints one row: size_cells,flash_bytes,format,successes,collisions,timeouts,starts\n"
         "(flash_bytes: the mu tables, one per joint).");
}

static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static eval_start_t starts[EVAL_MAX_STARTS];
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
} pil_ctx_t;

static int host_policy(void *vctx, const arm_state_t *s, double tau[RLARM_JOINTS], double *v)
{
    pil_ctx_t *c = vctx;
    float x[RLARM_INPUTS], t[RLARM_JOINTS];
    trainer_input(s, x);
    const uint32_t flags = ctrl_step(&c->ctrl, x, t);
    if (c->step < c->max_steps) {
        uint32_t *r = c->rec + ((size_t)c->start * (size_t)c->max_steps + (size_t)c->step) *
                                   (size_t)PIL_WORDS;
        for (int j = 0; j < RLARM_JOINTS; j++)
            r[j] = pil_f2u(t[j]);
        r[RLARM_JOINTS] = flags;
    }
    c->step++;
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = t[j];
    if (v)
        *v = 0.0;
    return 0;
}

static int pil_policy(void *vctx, const arm_state_t *s, double tau[RLARM_JOINTS], double *v)
{
    pil_ctx_t *c = vctx;
    float x[RLARM_INPUTS];
    char line[128];
    uint32_t tf[PIL_WORDS];
    trainer_input(s, x);
    const int rc = pil_link_step(&c->link, x, tf, line, sizeof line);
    if (rc == -1)
        return cli_error(CMD, "firmware did not answer at start %d step %d", c->start, c->step), 3;
    if (rc != 0)
        return cli_error(CMD, "firmware said '%s' at start %d step %d", line, c->start, c->step), 3;
    if (c->step < c->max_steps) {
        const uint32_t *r =
            c->rec + ((size_t)c->start * (size_t)c->max_steps + (size_t)c->step) *
                         (size_t)PIL_WORDS;
        c->steps_checked++;
        if (memcmp(r, tf, sizeof tf) != 0) {
            if (c->mismatches < 5) {
                fprintf(stderr, "rlarm pil: start %d step %d: host", c->start, c->step);
                for (int k = 0; k < PIL_WORDS; k++)
                    fprintf(stderr, " %08x", (unsigned)r[k]);
                fprintf(stderr, ", firmware");
                for (int k = 0; k < PIL_WORDS; k++)
                    fprintf(stderr, " %08x", (unsigned)tf[k]);
                fprintf(stderr, " (torques, then flags)\n");
            }
            c->mismatches++;
        }
    }
    c->step++;
    for (int j = 0; j < RLARM_JOINTS; j++)
        tau[j] = pil_u2f(tf[j]);
    if (v)
        *v = 0.0;
    return 0;
}

typedef struct {
    int success, collision, timeout;
} counts_t;

static void count(const eval_result_t *r, int n, counts_t *c)
{
    memset(c, 0, sizeof *c);
    for (int i = 0; i < n; i++) {
        if (r[i].outcome == RL_EV_SUCCESS)
            c->success++;
        else if (r[i].outcome == RL_EV_NONE)
            c->timeout++;
        else
            c->collision++;
    }
}

int cmd_pil(int argc, char **argv)
{
    const char *tables = "runs/last/tables.bin", *format = "f32", *elf = NULL;
    const char *qemu = "qemu-system-arm", *scn_path = NULL;
    int csv = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        if (!strcmp(a, "--help")) {
            usage();
            return 0;
        } else if (!strcmp(a, "--csv")) {
            csv = 1;
        } else if (!(v = cli_value(CMD, argc, argv, &i))) {
            return EXIT_BADARG;
        } else if (!strcmp(a, "--tables")) {
            tables = v;
        } else if (!strcmp(a, "--format")) {
            if (strcmp(v, "f32") != 0 && strcmp(v, "i16") != 0)
                return cli_error(CMD, "--format: '%s' is not f32 or i16", v);
            format = v;
        } else if (!strcmp(a, "--firmware")) {
            elf = v;
        } else if (!strcmp(a, "--qemu")) {
            qemu = v;
        } else if (!strcmp(a, "--scenario")) {
            scn_path = v;
        } else {
            return cli_error(CMD, "unknown option '%s' (see --help)", a);
        }
    }
    static scenario_t scn;
    static cspace_t map;
    tbl_meta_t meta;
    char err[512];
    if (tbl_open(tables, scn_path, &scn, &meta, weights, sizeof weights / sizeof weights[0], err,
                 sizeof err) != 0)
        return cli_error(CMD, "%s", err);

    /* The descriptor, as the exporter writes it into the header. */
    static ctab_t ct;
    const uint32_t size = meta.layout.size;
    ctab_build(&ct, &meta.layout, weights, !strcmp(format, "i16") ? CTRL_FMT_I16 : CTRL_FMT_F32,
               CTAB_MU);
    const ctrl_tables_t *tab = &ct.tab;
    static pil_ctx_t ctx;
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    const int rc = ctrl_init(&ctx.ctrl, tab, &lim);
    if (rc != CTRL_OK)
        return cli_error(CMD, "%s: ctrl_init refused the tables (%d)", tables, rc);

    cspace_build(&map, &scn);
    const int n = eval_starts(&scn, &map, 0, 1ul, starts, EVAL_MAX_STARTS);
    ctx.max_steps = scn.max_steps;
    ctx.rec = calloc((size_t)n * (size_t)scn.max_steps * (size_t)PIL_WORDS, sizeof *ctx.rec);
    if (!ctx.rec)
        return cli_error(CMD, "out of memory"), 1;

    /* Host reference; for float tables also the trainer's greedy evaluation. */
    int greedy_same = 0;
    long faults = 0;
    eval_greedy_t g = {&meta.layout, weights};
    for (int i = 0; i < n; i++) {
        ctrl_reset(&ctx.ctrl);
        ctx.start = i;
        ctx.step = 0;
        eval_run(&scn, &starts[i], host_policy, &ctx, NULL, NULL, &host_res[i]);
        faults += (long)ctx.ctrl.faults;
        eval_result_t gr;
        eval_run(&scn, &starts[i], eval_greedy, &g, NULL, NULL, &gr);
        greedy_same += gr.outcome == host_res[i].outcome && gr.steps == host_res[i].steps;
    }
    counts_t hc;
    count(host_res, n, &hc);
    if (csv) {
        printf("%u,%u,%s,%d,%d,%d,%d\n", (unsigned)size, (unsigned)(size * (unsigned)RLARM_JOINTS * (tab->format == CTRL_FMT_I16 ? 2u : 4u)),
               format, hc.success, hc.collision, hc.timeout, n);
        free(ctx.rec);
        return 0;
    }
    printf("pil %s: %s, %u cells%s: host controller over %d starts: success %d, collision %d, "
           "timeout %d; faulted steps %ld; same outcome and steps as `rlarm eval` at %d/%d\n",
           format, tables, (unsigned)size, meta.layout.hashed ? " (hashed)" : "", n, hc.success,
           hc.collision, hc.timeout, faults, greedy_same, n);
    if (!elf) {
        free(ctx.rec);
        return 0;
    }

    /* Processor in the loop. */
    if (pil_link_start(&ctx.link, qemu, elf) != 0)
        return cli_error(CMD, "cannot start %s", qemu), 1;
    char line[256];
    int bad = 0;
    uint32_t crc = 0;
    pil_banner_t bn;
    const int brc = pil_link_banner(&ctx.link, &bn, line, sizeof line);
    if (brc == -1) {
        cli_error(CMD, "%s: no banner from the firmware (is %s runnable?)", elf, qemu);
        bad = 1;
    } else if (brc != 0) {
        cli_error(CMD, "%s: unexpected banner '%s'", elf, line);
        bad = 1;
    } else if (pil_file_crc(tables, &crc) != 0 || bn.crc != crc ||
               bn.layout_id != pil_layout_id(&meta.layout) || bn.format != tab->format ||
               bn.size != size) {
        cli_error(CMD, "%s was built from other tables or format (banner '%s'; %s: crc %08x "
                  "layout %08x format %u)",
                  elf, line, tables, (unsigned)crc, (unsigned)pil_layout_id(&meta.layout),
                  (unsigned)tab->format);
        bad = 1;
    }
    int same_outcome = 0, same_steps = 0;
    const double t0 = clock_now_s();
    for (int i = 0; i < n && !bad; i++) {
        eval_result_t r;
        if (pil_link_reset(&ctx.link) != 0) {
            cli_error(CMD, "firmware did not reset at start %d", i);
            bad = 1;
            break;
        }
        ctx.start = i;
        ctx.step = 0;
        if (eval_run(&scn, &starts[i], pil_policy, &ctx, NULL, NULL, &r) != 0) {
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
