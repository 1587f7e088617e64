/*
 * pil.c - the processor-in-the-loop firmware of every port: the controller with
 * the compiled-in tables (rlarm_tables_gen.h, from tools/rlarm_export.py), served
 * over the port's serial link (board.h) in a line protocol. The host (`rlarm pil`)
 * integrates the arm.
 *
 * Protocol, one line each way, every number the hex of its IEEE 754 bits so that
 * nothing is lost in printing:
 *   boot           <- "RLARM-PIL 1 fmt=F layout=LLLLLLLL crc=CCCCCCCC size=N learn=0|1
 *                      dt_us=D board=NAME"
 *   "S x0 x1 x2 x3" -> board_step(x): the port's control loop steps on x (the
 *                      RLARM_STATE joint readings)   <- "T tau0 tau1 flags"
 *   "D dx dy"       -> (goal builds) ctrl_set_dest(D) <- "OK", or "E" and the
 *                      old destination kept when ctrl_set_dest refuses it
 *   "L x0 x1 x2 x3 r e" -> ctrl_learn_step (learn builds only; e = AGENT_GO 0,
 *                      AGENT_TERMINAL 1, AGENT_TIMEOUT 2)        <- "T tau0 tau1 flags"
 *   "W"             -> (learn builds) ctrl_crc32 of the RAM weight table <- "W crc"
 *   "R"             -> ctrl_reset             <- "OK"
 *   "B n"           -> bench_run (bench.h): n ctrl_step calls over built-in states,
 *                      in thread mode, the port's counter read around each (RISC-V:
 *                      minstret; a Cortex-M part: DWT cycles, 0 under qemu)
 *                                             <- "BENCH n faults cmin cmax"
 *   "Q"             -> leave main with 0 (qemu ends with status 0)
 * Anything else <- "E". A refused ctrl_init prints "FAIL ctrl_init N" and enters
 * board_safe_state(BOARD_SAFE_INIT, N).
 */
#include <stdint.h>

#include "bench.h"
#include "board.h"
#include "rlarm_config.h"
#include "rlarm_ctrl.h"
#include "rlarm_tables_gen.h"

static ctrl_instance_t ctrl;
#if RLARM_CTRL_LEARN
/* The on-line learner's RAM table: every function, float, cell-major. */
static float ram_w[RLARM_TABLES_SIZE * RLARM_FUNCS];
#endif

static void put_str(const char *s)
{
    while (*s)
        board_putc(*s++);
}

static void put_hex(uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    for (int s = 28; s >= 0; s -= 4)
        board_putc(digits[(v >> s) & 0xFu]);
}



/* Read one line (at most cap-1 bytes kept) into buf. */
static void get_line(char *buf, int cap)
{
    int n = 0;
    for (;;) {
        const char c = board_getc();
        if (c == '\n')
            break;
        if (c != '\r' && n < cap - 1)
            buf[n++] = c;
    }
    buf[n] = '\0';
}

/* Parse hex words separated by spaces after the command letter; returns how many. */
static int parse_hex(const char *p, uint32_t *out, int max)
{
    int n = 0;
    while (*p && n < max) {
        while (*p == ' ')
            p++;
        if (!*p)
            break;
        uint32_t v = 0;
        int digits = 0;
        for (; *p && *p != ' '; p++, digits++) {
            const char c = *p;
            const uint32_t d = c >= '0' && c <= '9'   ? (uint32_t)(c - '0')
                               : c >= 'a' && c <= 'f' ? (uint32_t)(c - 'a' + 10)
                               : c >= 'A' && c <= 'F' ? (uint32_t)(c - 'A' + 10)
                                                      : 16u;
            if (d > 15u || digits >= 8)
                return -1;
            v = (v << 4) | d;
        }
        out[n++] = v;
    }
    return n;
}

static void reply_tau(const float tau[RLARM_JOINTS], uint32_t flags)
{
    board_putc('T');
    for (int j = 0; j < RLARM_JOINTS; j++) {
        board_putc(' ');
        put_hex(rlarm_f2u(tau[j]));
    }
    board_putc(' ');
    put_hex(flags);
    board_putc('\n');
}

int main(void)
{
    static char line[96];
    uint32_t v[8];
    ctrl_limits_t lim;
    board_init();
    ctrl_limits_default(&lim);
    const int rc = ctrl_init(&ctrl, &rlarm_tables, &lim);
    if (rc != CTRL_OK) {
        put_str("FAIL ctrl_init ");
        put_hex((uint32_t)-rc);
        board_putc('\n');
        board_safe_state(BOARD_SAFE_INIT, (uint32_t)-rc);
    }
#if RLARM_CTRL_LEARN
    {
        learner_params_t p;
        learner_default_params(&p);
        for (int j = 0; j < RLARM_JOINTS; j++)
            p.mu_max[j] = lim.torque_max;
        if (ctrl_learn_init(&ctrl, &p, ram_w, CTRL_LEARN_SEED) != CTRL_OK) {
            put_str("FAIL ctrl_learn_init\n");
            return 1;
        }
    }
#endif
    put_str("RLARM-PIL 1 fmt=");
    board_putc((char)('0' + RLARM_TABLES_FORMAT));
    put_str(" layout=");
    put_hex(RLARM_TABLES_LAYOUT_ID);
    put_str(" crc=");
    put_hex(RLARM_TABLES_SRC_CRC32);
    put_str(" size=");
    put_hex(RLARM_TABLES_SIZE);
    put_str(RLARM_CTRL_LEARN ? " learn=1" : " learn=0");
    put_str(" dt_us=");
    put_hex(RLARM_TABLES_DT_US);
    put_str(" board=");
    put_str(board_name);
    board_putc('\n');
    board_start(&ctrl);
    for (;;) {
        get_line(line, (int)sizeof line);
        const int n = parse_hex(line + 1, v, 8);
        float x[RLARM_STATE], tau[RLARM_JOINTS];
        if (line[0] == 'S' && n == RLARM_STATE) {
            for (int i = 0; i < RLARM_STATE; i++)
                x[i] = rlarm_u2f(v[i]);
            const uint32_t flags = board_step(&ctrl, x, tau);
            reply_tau(tau, flags);
#if RLARM_GOAL_INPUTS > 0
        } else if (line[0] == 'D' && n == 2) {
            const float d[2] = {rlarm_u2f(v[0]), rlarm_u2f(v[1])};
            put_str(ctrl_set_dest(&ctrl, d) == CTRL_OK ? "OK\n" : "E\n");
#endif
#if RLARM_CTRL_LEARN
        } else if (line[0] == 'L' && n == RLARM_STATE + 2) {
            for (int i = 0; i < RLARM_STATE; i++)
                x[i] = rlarm_u2f(v[i]);
            const uint32_t flags =
                ctrl_learn_step(&ctrl, x, rlarm_u2f(v[RLARM_STATE]), (int)(v[RLARM_STATE + 1] & 3u), tau);
            reply_tau(tau, flags);
        } else if (line[0] == 'W' && n == 0) {
            put_str("W ");
            put_hex(ctrl_crc32(0, ram_w, sizeof ram_w));
            put_str("\n");
#endif
        } else if (line[0] == 'R' && n == 0) {
            ctrl_reset(&ctrl);
            put_str("OK\n");
        } else if (line[0] == 'B' && n == 1) {
            uint32_t cmin, cmax;
            const uint32_t faults = bench_run(&ctrl, v[0], board_counter, &cmin, &cmax);
            put_str("BENCH ");
            put_hex(v[0]);
            board_putc(' ');
            put_hex(faults);
            board_putc(' ');
            put_hex(cmin);
            board_putc(' ');
            put_hex(cmax);
            board_putc('\n');
        } else if (line[0] == 'Q') {
            return 0;
        } else {
            put_str("E\n");
        }
    }
}
