/*
 * pil_main.c - the processor-in-the-loop firmware: the controller with the
 * compiled-in tables (rlarm_tables_gen.h, from tools/rlarm_export.py), served
 * over UART0 in a line protocol. The host (`rlarm pil`) integrates the arm.
 *
 * Protocol, one line each way, every number the hex of its IEEE 754 bits so that
 * nothing is lost in printing:
 *   boot           <- "RLARM-PIL 1 fmt=F layout=LLLLLLLL crc=CCCCCCCC size=N learn=0|1"
 *   "S x0 x1 x2 x3" -> ctrl_step(x)           <- "T tau0 tau1 flags"
 *   "L x0 x1 x2 x3 r e" -> ctrl_learn_step (learn builds only; e = AGENT_GO 0,
 *                      AGENT_TERMINAL 1, AGENT_TIMEOUT 2)        <- "T tau0 tau1 flags"
 *   "R"             -> ctrl_reset             <- "OK"
 *   "B n"           -> n steps over built-in states, for instruction counting
 *                      (bench_begin / bench_end bracket them)   <- "BENCH n faults"
 *   "Q"             -> exit through semihosting (qemu ends with status 0)
 * Anything else <- "E".
 */
#include <stdint.h>

#include "rlarm_config.h"
#include "rlarm_ctrl.h"
#include "rlarm_tables_gen.h"
#include "semihost.h"
#include "uart.h"

static ctrl_instance_t ctrl;
#if RLARM_CTRL_LEARN
/* The on-line learner's RAM table: every function, float, cell-major. */
static float ram_w[RLARM_TABLES_SIZE * RLARM_FUNCS];
#endif

/* Bench markers: the instruction counter (tools/fw_icount.py) segments the
 * execution trace at these addresses. noinline so they exist. */
void bench_begin(void) __attribute__((noinline));
void bench_end(void) __attribute__((noinline));
void bench_begin(void)
{
    __asm volatile("" ::: "memory");
}
void bench_end(void)
{
    __asm volatile("" ::: "memory");
}

static void put_hex(uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    for (int s = 28; s >= 0; s -= 4)
        uart_putc(digits[(v >> s) & 0xFu]);
}

static uint32_t f2u(float f)
{
    union {
        float f;
        uint32_t u;
    } c;
    c.f = f;
    return c.u;
}

static float u2f(uint32_t u)
{
    union {
        float f;
        uint32_t u;
    } c;
    c.u = u;
    return c.f;
}

/* Read one line (at most cap-1 bytes kept) into buf. */
static void get_line(char *buf, int cap)
{
    int n = 0;
    for (;;) {
        const char c = uart_getc();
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
    uart_putc('T');
    for (int j = 0; j < RLARM_JOINTS; j++) {
        uart_putc(' ');
        put_hex(f2u(tau[j]));
    }
    uart_putc(' ');
    put_hex(flags);
    uart_putc('\n');
}

/* n greedy steps at states spread over the accepted box (a 32-bit LCG), rates
 * within +/-20 rad/s. Each timed step is the second of a pair that the sensor
 * supervisor accepts (after ctrl_reset, a reading, then one a period later on the
 * same rates), so that the count includes all its checks. */
static uint32_t bench(uint32_t n)
{
    uint32_t seed = 12345u, faults = 0;
    float x[RLARM_INPUTS], tau[RLARM_JOINTS];
    for (uint32_t s = 0; s < n; s++) {
        for (int i = 0; i < RLARM_INPUTS; i++) {
            seed = seed * 1664525u + 1013904223u;
            const float u = (float)(seed >> 8) * (1.0f / 16777216.0f);
            x[i] = ctrl.in_lo[i] + (ctrl.in_hi[i] - ctrl.in_lo[i]) * u;
            if (i % 2)
                x[i] *= 20.0f / ctrl.lim.rate_max;
        }
        ctrl_reset(&ctrl);
        (void)ctrl_step(&ctrl, x, tau);
        for (int j = 0; j < RLARM_JOINTS; j++)
            x[2 * j] += x[2 * j + 1] * SUPER_DT;
        bench_begin();
        faults += ctrl_step(&ctrl, x, tau) != 0u;
        bench_end();
    }
    return faults;
}

int main(void)
{
    static char line[96];
    uint32_t v[8];
    ctrl_limits_t lim;
    uart_init();
    ctrl_limits_default(&lim);
    if (ctrl_init(&ctrl, &rlarm_tables, &lim) != CTRL_OK) {
        uart_puts("FAIL ctrl_init\n");
        return 1;
    }
#if RLARM_CTRL_LEARN
    {
        learner_params_t p;
        learner_default_params(&p);
        p.mu_max = lim.torque_max;
        if (ctrl_learn_init(&ctrl, &p, ram_w, 1u) != CTRL_OK) {
            uart_puts("FAIL ctrl_learn_init\n");
            return 1;
        }
    }
#endif
    uart_puts("RLARM-PIL 1 fmt=");
    uart_putc((char)('0' + RLARM_TABLES_FORMAT));
    uart_puts(" layout=");
    put_hex(RLARM_TABLES_LAYOUT_ID);
    uart_puts(" crc=");
    put_hex(RLARM_TABLES_SRC_CRC32);
    uart_puts(" size=");
    put_hex(RLARM_TABLES_SIZE);
    uart_puts(RLARM_CTRL_LEARN ? " learn=1\n" : " learn=0\n");
    for (;;) {
        get_line(line, (int)sizeof line);
        const int n = parse_hex(line + 1, v, 8);
        float x[RLARM_INPUTS], tau[RLARM_JOINTS];
        if (line[0] == 'S' && n == RLARM_INPUTS) {
            for (int i = 0; i < RLARM_INPUTS; i++)
                x[i] = u2f(v[i]);
            const uint32_t flags = ctrl_step(&ctrl, x, tau);
            reply_tau(tau, flags);
#if RLARM_CTRL_LEARN
        } else if (line[0] == 'L' && n == RLARM_INPUTS + 2) {
            for (int i = 0; i < RLARM_INPUTS; i++)
                x[i] = u2f(v[i]);
            const uint32_t flags =
                ctrl_learn_step(&ctrl, x, u2f(v[RLARM_INPUTS]), (int)(v[RLARM_INPUTS + 1] & 3u), tau);
            reply_tau(tau, flags);
#endif
        } else if (line[0] == 'R' && n == 0) {
            ctrl_reset(&ctrl);
            uart_puts("OK\n");
        } else if (line[0] == 'B' && n == 1) {
            const uint32_t faults = bench(v[0]);
            uart_puts("BENCH ");
            put_hex(v[0]);
            uart_putc(' ');
            put_hex(faults);
            uart_putc('\n');
        } else if (line[0] == 'Q') {
            return 0;
        } else {
            uart_puts("E\n");
        }
    }
}
