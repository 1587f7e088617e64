/* pil.c - `rlarm pil`: the controller of firmware/ctrl in closed loop with the host
 * arm, on the host alone or processor-in-the-loop (the firmware under qemu).
 *
 * The host reference runs ctrl_step (the same source the firmware compiles) on
 * descriptor tables built here from the tables file: float32 copied, or int16
 * quantized by ctrl_quantize_i16 exactly as tools/rlarm_export.py does. With
 * --firmware, qemu (--machine: mps2-an386, netduinoplus2 or virt) runs the image,
 * its UART on qemu's stdio (our pipes); every control step the host sends the state as the hex of
 * its float bits ("S x0 x1 x2 x3"), the firmware answers "T tau0 tau1 flags",
 * the host integrates. Start by start, outcome, steps and every torque's bits must
 * equal the host reference's; any difference fails the command (exit 1).
 */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "eval.h"
#include "rlarm_ctrl.h"
#include "tables.h"
#include "train.h"

#define CMD "pil"
#define PIL_TIMEOUT_MS 20000

static void usage(void)
{
    puts("usage: rlarm pil [--tables FILE] [--format f32|i16] [--firmware ELF] [--qemu PATH]\n"
         "                 [--machine mps2-an386|netduinoplus2|virt] [--starts N] [--csv]\n"
         "                 [--scenario FILE]\n"
         "Evaluates the controller (firmware/ctrl, greedy tau = mu(x)) with FILE's tables\n"
         "(default runs/last/tables.bin) in float32 or int16 from the fixed start set, on\n"
         "the host. With --firmware, also runs ELF under qemu (--qemu, default\n"
         "qemu-system-arm; -M --machine, default mps2-an386) in closed loop and requires\n"
         "the same outcome, steps and torque bits at every start. --starts N: only the\n"
         "first N starts of the set (a shorter fixed run).\n"
         "--csv prints one row: size_cells,flash_bytes,format,successes,collisions,timeouts,starts\n"
         "(flash_bytes: the mu1 and mu2 tables).");
}

static float weights[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static float f32_tab[2][RLARM_CMAC_CAPACITY];
static int16_t i16_tab[2][RLARM_CMAC_CAPACITY];
static eval_start_t starts[EVAL_MAX_STARTS];
static eval_result_t host_res[EVAL_MAX_STARTS];

/* The host policy: ctrl_step, every torque's bits recorded (or compared). */
typedef struct {
    ctrl_instance_t ctrl;  /* the host controller */
    uint32_t *rec;         /* 3 words per step: tau0, tau1 bits, flags */
    int max_steps;         /* room per start */
    int start;             /* current start */
    int step;              /* current step */
    /* PIL */
    int to_fw, from_fw;    /* pipes to and from qemu */
    char buf[4096];        /* received bytes not yet consumed */
    size_t have;           /* bytes in buf */
    long mismatches;       /* steps whose torques or flags differ */
    long steps_checked;    /* steps compared */
    double wait_s;         /* time spent waiting for the firmware */
} pil_ctx_t;

static uint32_t f2u(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static float u2f(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int host_policy(void *vctx, const arm_state_t *s, double tau[2], double *v)
{
    pil_ctx_t *c = vctx;
    float x[RLARM_INPUTS], t[RLARM_JOINTS];
    trainer_input(s, x);
    const uint32_t flags = ctrl_step(&c->ctrl, x, t);
    if (c->step < c->max_steps) {
        uint32_t *r = c->rec + ((size_t)c->start * (size_t)c->max_steps + (size_t)c->step) * 3u;
        r[0] = f2u(t[0]);
        r[1] = f2u(t[1]);
        r[2] = flags;
    }
    c->step++;
    tau[0] = t[0];
    tau[1] = t[1];
    if (v)
        *v = 0.0;
    return 0;
}

/* One line from the firmware into line (NUL-terminated, no newline). 0, or -1 on
 * timeout, EOF or overflow. */
static int fw_line(pil_ctx_t *c, char *line, size_t cap)
{
    const double t0 = now_s();
    for (;;) {
        char *nl = memchr(c->buf, '\n', c->have);
        if (nl) {
            const size_t n = (size_t)(nl - c->buf);
            if (n + 1 > cap)
                return -1;
            memcpy(line, c->buf, n);
            line[n] = '\0';
            if (n && line[n - 1] == '\r')
                line[n - 1] = '\0';
            memmove(c->buf, nl + 1, c->have - n - 1);
            c->have -= n + 1;
            c->wait_s += now_s() - t0;
            return 0;
        }
        if (c->have == sizeof c->buf)
            return -1;
        struct pollfd p = {c->from_fw, POLLIN, 0};
        const int r = poll(&p, 1, PIL_TIMEOUT_MS);
        if (r <= 0)
            return -1;
        const ssize_t got = read(c->from_fw, c->buf + c->have, sizeof c->buf - c->have);
        if (got <= 0)
            return -1;
        c->have += (size_t)got;
    }
}

static int fw_send(pil_ctx_t *c, const char *text)
{
    size_t n = strlen(text);
    while (n) {
        const ssize_t w = write(c->to_fw, text, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        text += w;
        n -= (size_t)w;
    }
    return 0;
}

/* Parse the words of line after prefix: n fields, each "KEY=HEX" or "HEX" (key given
 * as "" when bare), hexadecimal with at most 8 digits. Further space-separated words
 * may follow (the banner carries more than the host checks). 0 on a match. */
static int parse_hex_fields(const char *line, const char *prefix, const char *const keys[],
                            int n, uint32_t out[])
{
    const size_t lp = strlen(prefix);
    if (strncmp(line, prefix, lp) != 0)
        return -1;
    const char *p = line + lp;
    for (int k = 0; k < n; k++) {
        if (*p != ' ')
            return -1;
        p++;
        const size_t lk = strlen(keys[k]);
        if (strncmp(p, keys[k], lk) != 0)
            return -1;
        p += lk;
        char *end;
        errno = 0;
        const unsigned long v = strtoul(p, &end, 16);
        if (end == p || end - p > 8 || errno != 0 || v > 0xffffffffUL)
            return -1;
        out[k] = (uint32_t)v;
        p = end;
    }
    return *p == '\0' || *p == '\n' || *p == ' ' ? 0 : -1;
}

static int pil_policy(void *vctx, const arm_state_t *s, double tau[2], double *v)
{
    pil_ctx_t *c = vctx;
    float x[RLARM_INPUTS];
    char out[128], line[128];
    trainer_input(s, x);
    snprintf(out, sizeof out, "S %08x %08x %08x %08x\n", (unsigned)f2u(x[0]), (unsigned)f2u(x[1]),
             (unsigned)f2u(x[2]), (unsigned)f2u(x[3]));
    if (fw_send(c, out) != 0 || fw_line(c, line, sizeof line) != 0)
        return cli_error(CMD, "firmware did not answer at start %d step %d", c->start, c->step), 3;
    static const char *const bare[3] = {"", "", ""};
    uint32_t tf[3];
    if (parse_hex_fields(line, "T", bare, 3, tf) != 0)
        return cli_error(CMD, "firmware said '%s' at start %d step %d", line, c->start, c->step), 3;
    if (c->step < c->max_steps) {
        const uint32_t *r =
            c->rec + ((size_t)c->start * (size_t)c->max_steps + (size_t)c->step) * 3u;
        c->steps_checked++;
        if (r[0] != tf[0] || r[1] != tf[1] || r[2] != tf[2]) {
            if (c->mismatches < 5)
                fprintf(stderr,
                        "rlarm pil: start %d step %d: host %08x %08x flags %x, firmware %08x "
                        "%08x flags %x\n",
                        c->start, c->step, (unsigned)r[0], (unsigned)r[1], (unsigned)r[2],
                        (unsigned)tf[0], (unsigned)tf[1], (unsigned)tf[2]);
            c->mismatches++;
        }
    }
    c->step++;
    tau[0] = u2f(tf[0]);
    tau[1] = u2f(tf[1]);
    if (v)
        *v = 0.0;
    return 0;
}

/* CRC-32 of the layout as tools/rlarm_export.py's RLARM_TABLES_LAYOUT_ID. */
static uint32_t layout_id(const cmac_layout_t *L)
{
    unsigned char b[12 + 12 * RLARM_INPUTS], *p = b;
    const uint32_t head[3] = {RLARM_CMAC_K, L->size, L->hashed};
    for (int i = 0; i < 3; i++, p += 4)
        for (int k = 0; k < 4; k++)
            p[k] = (unsigned char)(head[i] >> (8 * k));
    for (int part = 0; part < 3; part++)
        for (int i = 0; i < RLARM_INPUTS; i++, p += 4) {
            const uint32_t u = part == 0 ? f2u(L->lo[i]) : part == 1 ? f2u(L->width[i]) : L->q[i];
            for (int k = 0; k < 4; k++)
                p[k] = (unsigned char)(u >> (8 * k));
        }
    return tbl_crc32(0, b, sizeof b);
}

/* The CRC-32 stored at the end of a tables file. */
static int file_crc(const char *path, uint32_t *crc)
{
    unsigned char b[4] = {0, 0, 0, 0};
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    const int ok = fseek(f, -4L, SEEK_END) == 0 && fread(b, 1, 4, f) == 4;
    fclose(f);
    if (!ok)
        return -1;
    *crc = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
    return ok ? 0 : -1;
}

/* The qemu boards of the ports (firmware/port/): -M and the options each needs.
 * netduinoplus2: virtual time from the instruction count (1 ns each) and idle
 * time skipped, so that waiting for the 50 Hz control tick costs no wall time
 * (the image steps in its timer interrupt). virt: no firmware but the image. */
static const struct {
    const char *name, *opt, *val;
} machines[] = {
    {"mps2-an386", NULL, NULL},
    {"netduinoplus2", "-icount", "shift=0,sleep=off"},
    {"virt", "-bios", "none"},
};

static pid_t start_qemu(const char *qemu, int m, const char *elf, int *to, int *from)
{
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0)
        return -1;
    const pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        dup2(in[0], 0);
        dup2(out[1], 1);
        close(in[0]);
        close(in[1]);
        close(out[0]);
        close(out[1]);
        const char *args[] = {qemu, "-M", machines[m].name, "-display", "none", "-monitor", "none",
                              "-serial", "stdio", "-semihosting-config", "enable=on,target=native",
                              "-kernel", elf, machines[m].opt, machines[m].val, NULL};
        execvp(qemu, (char *const *)(uintptr_t)args);
        fprintf(stderr, "rlarm pil: cannot run %s: %s\n", qemu, strerror(errno));
        _exit(127);
    }
    close(in[0]);
    close(out[1]);
    *to = in[1];
    *from = out[0];
    return pid;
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
    int csv = 0, machine = 0;
    long max_starts = EVAL_MAX_STARTS;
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
        } else if (!strcmp(a, "--starts")) {
            if (cli_long(CMD, "--starts", v, 1, EVAL_MAX_STARTS, &max_starts) != 0)
                return EXIT_BADARG;
        } else if (!strcmp(a, "--machine")) {
            const int nm = (int)(sizeof machines / sizeof machines[0]);
            for (machine = 0; machine < nm && strcmp(v, machines[machine].name) != 0; machine++)
                ;
            if (machine == nm)
                return cli_error(CMD, "--machine: '%s' is not mps2-an386, netduinoplus2 or virt", v);
        } else if (!strcmp(a, "--scenario")) {
            scn_path = v;
        } else {
            return cli_error(CMD, "unknown option '%s' (see --help)", a);
        }
    }
    static scenario_t scn;
    static cspace_t map;
    tbl_meta_t meta;
    if (eval_open(CMD, tables, scn_path, &scn, &meta, weights, sizeof weights / sizeof weights[0]))
        return EXIT_BADARG;

    /* The descriptor, as the exporter writes it into the header. */
    static ctrl_tables_t tab;
    const int i16 = !strcmp(format, "i16");
    const uint32_t size = meta.layout.size;
    memset(&tab, 0, sizeof tab);
    tab.version = CTRL_TABLES_VERSION;
    memcpy(tab.lo, meta.layout.lo, sizeof tab.lo);
    memcpy(tab.width, meta.layout.width, sizeof tab.width);
    memcpy(tab.q, meta.layout.q, sizeof tab.q);
    tab.size = size;
    tab.hashed = meta.layout.hashed;
    tab.format = i16 ? CTRL_FMT_I16 : CTRL_FMT_F32;
    for (int j = 0; j < 2; j++) {
        const int f = RLARM_F_MU(j);
        if (i16) {
            tab.scale[f] = ctrl_quantize_i16(weights + f, RLARM_FUNCS, size, i16_tab[j]);
            tab.i16[f] = i16_tab[j];
        } else {
            for (uint32_t cell = 0; cell < size; cell++)
                f32_tab[j][cell] = weights[cell * RLARM_FUNCS + (uint32_t)f];
            tab.f32[f] = f32_tab[j];
        }
    }
    tab.dt = meta.dt;
    tab.crc32 = ctrl_tables_crc32(&tab);
    static pil_ctx_t ctx;
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    const int rc = ctrl_init(&ctx.ctrl, &tab, &lim);
    if (rc != CTRL_OK)
        return cli_error(CMD, "%s: ctrl_init refused the tables (%d)", tables, rc);

    cspace_build(&map, &scn);
    const int n = eval_starts(&scn, &map, 0, 1ul, starts, (int)max_starts);
    ctx.max_steps = scn.max_steps;
    ctx.rec = calloc((size_t)n * (size_t)scn.max_steps * 3u, sizeof *ctx.rec);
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
        eval_run(&scn, &starts[i], host_policy, &ctx, NULL, &host_res[i]);
        faults += (long)ctx.ctrl.faults;
        eval_result_t gr;
        eval_run(&scn, &starts[i], eval_greedy, &g, NULL, &gr);
        greedy_same += gr.outcome == host_res[i].outcome && gr.steps == host_res[i].steps;
    }
    counts_t hc;
    count(host_res, n, &hc);
    if (csv) {
        printf("%u,%u,%s,%d,%d,%d,%d\n", (unsigned)size, (unsigned)(size * 2u * (i16 ? 2u : 4u)),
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
    signal(SIGPIPE, SIG_IGN);
    const pid_t pid = start_qemu(qemu, machine, elf, &ctx.to_fw, &ctx.from_fw);
    if (pid < 0)
        return cli_error(CMD, "cannot start %s", qemu), 1;
    char line[256];
    int bad = 0;
    uint32_t crc = 0;
    if (fw_line(&ctx, line, sizeof line) != 0) {
        cli_error(CMD, "%s: no banner from the firmware", elf);
        bad = 1;
    } else {
        static const char *const keys[4] = {"fmt=", "layout=", "crc=", "size="};
        uint32_t bn[4];
        if (parse_hex_fields(line, "RLARM-PIL 1", keys, 4, bn) != 0) {
            cli_error(CMD, "%s: unexpected banner '%s'", elf, line);
            bad = 1;
        } else if (file_crc(tables, &crc) != 0 || bn[2] != crc || bn[1] != layout_id(&meta.layout) ||
                   bn[0] != tab.format || bn[3] != size) {
            cli_error(CMD, "%s was built from other tables or format (banner '%s'; %s: crc %08x "
                      "layout %08x format %u)",
                      elf, line, tables, (unsigned)crc, (unsigned)layout_id(&meta.layout),
                      (unsigned)tab.format);
            bad = 1;
        }
    }
    int same_outcome = 0, same_steps = 0;
    const double t0 = now_s();
    for (int i = 0; i < n && !bad; i++) {
        eval_result_t r;
        if (fw_send(&ctx, "R\n") != 0 || fw_line(&ctx, line, sizeof line) != 0 ||
            strcmp(line, "OK") != 0) {
            cli_error(CMD, "firmware did not reset at start %d", i);
            bad = 1;
            break;
        }
        ctx.start = i;
        ctx.step = 0;
        if (eval_run(&scn, &starts[i], pil_policy, &ctx, NULL, &r) != 0) {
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
    const double wall = now_s() - t0;
    fw_send(&ctx, "Q\n");
    close(ctx.to_fw);
    int status = 0;
    for (int k = 0; k < 100; k++) {
        if (waitpid(pid, &status, WNOHANG) == pid)
            break;
        if (k == 99) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
        }
        const struct timespec pause = {0, 20000000L};
        nanosleep(&pause, NULL);
    }
    close(ctx.from_fw);
    const int exit_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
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
