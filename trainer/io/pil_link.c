/* pil_link.c - the host end of the PIL link (see pil_link.h). */
#include "io/pil_link.h"

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "io/clock.h"
#include "rlarm_ctrl.h"

const char *pil_strerror(int status)
{
    static const char *const name[] = {
        [-PIL_OK] = "PIL_OK",
        [-PIL_E_START] = "PIL_E_START (no pipes or no process for qemu)",
        [-PIL_E_SILENT] = "PIL_E_SILENT (the firmware said nothing in time, or stopped)",
        [-PIL_E_PROTOCOL] = "PIL_E_PROTOCOL (the firmware's line is not the expected answer)",
    };
    const int k = -status;
    return k >= 0 && k < (int)(sizeof name / sizeof name[0]) ? name[k] : "unknown status";
}

/* One line from the firmware into line (NUL-terminated, no newline). 0, or -1 on
 * timeout, EOF or overflow. */
static int fw_line(pil_link_t *c, char *line, size_t cap)
{
    const double t0 = clock_now_s();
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
            c->wait_s += clock_now_s() - t0;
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

static int fw_send(pil_link_t *c, const char *text)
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
        const size_t lk = keys ? strlen(keys[k]) : 0u; /* NULL keys: bare numbers */
        if (keys && strncmp(p, keys[k], lk) != 0)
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

/* The qemu boards of the ports (firmware/port/): -M and the options each needs, in
 * the order of pil_machines. netduinoplus2: virtual time from the instruction count
 * (1 ns each) and idle time skipped, so that waiting for the 50 Hz control tick
 * costs no wall time (the image steps in its timer interrupt). virt: no firmware
 * but the image. */
const char *const pil_machines[] = {"mps2-an386", "netduinoplus2", "virt", NULL};
static const struct {
    const char *opt, *val;
} machine_opts[] = {{NULL, NULL}, {"-icount", "shift=0,sleep=off"}, {"-bios", "none"}};

int pil_link_start(pil_link_t *l, const char *qemu, int machine, const char *elf)
{
    int in[2], out[2];
    signal(SIGPIPE, SIG_IGN);
    l->have = 0;
    l->wait_s = 0.0;
    if (pipe(in) != 0 || pipe(out) != 0)
        return PIL_E_START;
    const pid_t pid = fork();
    if (pid < 0)
        return PIL_E_START;
    if (pid == 0) {
        dup2(in[0], 0);
        dup2(out[1], 1);
        close(in[0]);
        close(in[1]);
        close(out[0]);
        close(out[1]);
        const char *args[] = {qemu, "-M", pil_machines[machine], "-display", "none", "-monitor",
                              "none", "-serial", "stdio", "-semihosting-config",
                              "enable=on,target=native", "-kernel", elf,
                              machine_opts[machine].opt, machine_opts[machine].val, NULL};
        execvp(qemu, (char *const *)(uintptr_t)args);
        _exit(127); /* the parent sees no banner and a failed exit */
    }
    close(in[0]);
    close(out[1]);
    l->pid = pid;
    l->to_fw = in[1];
    l->from_fw = out[0];
    return 0;
}

int pil_link_banner(pil_link_t *l, pil_banner_t *b, char *line, size_t cap)
{
    static const char *const keys[4] = {"fmt=", "layout=", "crc=", "size="};
    uint32_t bn[4];
    if (fw_line(l, line, cap) != 0)
        return PIL_E_SILENT;
    if (parse_hex_fields(line, "RLARM-PIL 1", keys, 4, bn) != 0)
        return PIL_E_PROTOCOL;
    b->format = bn[0];
    b->layout_id = bn[1];
    b->crc = bn[2];
    b->size = bn[3];
    return 0;
}

int pil_link_reset(pil_link_t *l)
{
    char line[64];
    if (fw_send(l, "R\n") != 0 || fw_line(l, line, sizeof line) != 0)
        return PIL_E_SILENT;
    return strcmp(line, "OK") != 0 ? PIL_E_PROTOCOL : PIL_OK;
}

/* Send "<cmd> w0 w1 ..." (n words, each as hex) and read the "T tau0 tau1 [tau2]
 * flags" answer into tf; returns as pil_link_step. */
static int exchange(pil_link_t *l, char cmd, const uint32_t *words, int n,
                    uint32_t tf[PIL_WORDS], char *line, size_t cap)
{
    char out[16 + 9 * (RLARM_STATE + 2)];
    int len = snprintf(out, sizeof out, "%c", cmd);
    for (int i = 0; i < n; i++)
        len += snprintf(out + len, sizeof out - (size_t)len, " %08x", (unsigned)words[i]);
    snprintf(out + len, sizeof out - (size_t)len, "\n");
    if (fw_send(l, out) != 0 || fw_line(l, line, cap) != 0)
        return -1;
    return parse_hex_fields(line, "T", NULL, PIL_WORDS, tf) != 0 ? -2 : 0;
}

int pil_link_step(pil_link_t *l, const float x[RLARM_STATE], uint32_t tf[PIL_WORDS],
                  char *line, size_t cap)
{
    uint32_t w[RLARM_STATE];
    for (int i = 0; i < RLARM_STATE; i++)
        w[i] = rlarm_f2u(x[i]);
    return exchange(l, 'S', w, RLARM_STATE, tf, line, cap);
}

int pil_link_dest(pil_link_t *l, const float d[2])
{
    char out[32], line[64];
    snprintf(out, sizeof out, "D %08x %08x\n", (unsigned)rlarm_f2u(d[0]), (unsigned)rlarm_f2u(d[1]));
    if (fw_send(l, out) != 0 || fw_line(l, line, sizeof line) != 0)
        return PIL_E_SILENT;
    return strcmp(line, "OK") != 0 ? PIL_E_PROTOCOL : PIL_OK;
}

int pil_link_learn(pil_link_t *l, const float x[RLARM_STATE], float r, int end,
                   uint32_t tf[PIL_WORDS], char *line, size_t cap)
{
    uint32_t w[RLARM_STATE + 2];
    for (int i = 0; i < RLARM_STATE; i++)
        w[i] = rlarm_f2u(x[i]);
    w[RLARM_STATE] = rlarm_f2u(r);
    w[RLARM_STATE + 1] = (uint32_t)end;
    return exchange(l, 'L', w, RLARM_STATE + 2, tf, line, cap);
}

int pil_link_weights(pil_link_t *l, uint32_t *crc, char *line, size_t cap)
{
    if (fw_send(l, "W\n") != 0 || fw_line(l, line, cap) != 0)
        return -1;
    return parse_hex_fields(line, "W", NULL, 1, crc) != 0 ? -2 : 0;
}

int pil_link_stop(pil_link_t *l)
{
    int status = 0;
    fw_send(l, "Q\n");
    close(l->to_fw);
    for (int k = 0; k < 100; k++) {
        if (waitpid(l->pid, &status, WNOHANG) == l->pid)
            break;
        if (k == 99) {
            kill(l->pid, SIGKILL);
            waitpid(l->pid, &status, 0);
        }
        const struct timespec pause = {0, 20000000L};
        nanosleep(&pause, NULL);
    }
    close(l->from_fw);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

uint32_t pil_layout_id(const cmac_layout_t *L, const goal_geom_t *g)
{
    /* K, size, hashed; lo, width, q; in goal builds enc and the links */
    unsigned char b[12 + 12 * RLARM_INPUTS + (RLARM_GOAL_INPUTS ? 4 + 4 * RLARM_JOINTS : 0)], *p = b;
    const uint32_t head[3] = {RLARM_CMAC_K, L->size, L->hashed};
    for (int i = 0; i < 3; i++, p += 4)
        for (int k = 0; k < 4; k++)
            p[k] = (unsigned char)(head[i] >> (8 * k));
    for (int part = 0; part < 3; part++)
        for (int i = 0; i < RLARM_INPUTS; i++, p += 4) {
            const uint32_t u = part == 0   ? rlarm_f2u(L->lo[i])
                               : part == 1 ? rlarm_f2u(L->width[i])
                                           : L->q[i];
            for (int k = 0; k < 4; k++)
                p[k] = (unsigned char)(u >> (8 * k));
        }
#if RLARM_GOAL_INPUTS > 0
    for (int i = 0; i <= RLARM_JOINTS; i++, p += 4) {
        const uint32_t u = i == 0 ? g->enc : rlarm_f2u(g->link[i - 1]);
        for (int k = 0; k < 4; k++)
            p[k] = (unsigned char)(u >> (8 * k));
    }
#else
    (void)g;
#endif
    return ctrl_crc32(0, b, sizeof b);
}

int pil_file_crc(const char *path, uint32_t *crc)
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
    return 0;
}
