/*
 * pil_link.h - the host end of the processor-in-the-loop link: qemu runs a firmware
 * image (pil_machines: one per board port) with its UART on qemu's stdio (our pipes).
 *
 * The protocol (firmware/pil/pil.c), one line each way:
 *   firmware: "RLARM-PIL 1 fmt=F layout=L crc=C size=N ..." once at start (hex)
 *   host "R"                 -> "OK"             a new trial (ctrl_reset)
 *   host "S x0 x1 x2 x3"     -> "T tau0 tau1 flags"   one control step: the hex of
 *                                                the float bits in and out (the
 *                                                RLARM_STATE joint readings)
 *   host "D dx dy"           -> "OK" or "E"      goal images: ctrl_set_dest
 *   host "L x0 x1 x2 x3 r e" -> "T tau0 tau1 flags"   one on-line learning step
 *                                                (learn images; e = AGENT_GO/TERMINAL/TIMEOUT)
 *   host "W"                 -> "W crc"          ctrl_crc32 of the RAM weight table
 *   host "Q"                                     quit (qemu exits 0)
 */
#ifndef RLARM_PIL_LINK_H
#define RLARM_PIL_LINK_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>
#include "rlarm_cmac.h"
#include "rlarm_goal.h"

#define PIL_TIMEOUT_MS 20000 /* longest wait for one line from the firmware */
/* words of a "T" answer: the torques' bits, then the flags (three joints: 4) */
#define PIL_WORDS (RLARM_JOINTS + 1)

/* Status of the functions below. */
typedef enum {
    PIL_OK = 0,
    PIL_E_START = -1,    /* no pipes or no process for qemu */
    PIL_E_SILENT = -2,   /* no line within PIL_TIMEOUT_MS, the end of the stream, or overlong */
    PIL_E_PROTOCOL = -3  /* a line that is not the answer the protocol expects */
} pil_status_t;

/* The name and meaning of a status ("PIL_E_SILENT (...)"). */
const char *pil_strerror(int status);

typedef struct {
    pid_t pid;          /* qemu */
    int to_fw, from_fw; /* pipes to and from qemu */
    char buf[4096];     /* received bytes not yet consumed */
    size_t have;        /* bytes in buf */
    double wait_s;      /* time spent waiting for the firmware, s */
} pil_link_t;

/* The banner's fields. */
typedef struct {
    uint32_t format, layout_id, crc, size; /* ctrl table format, pil_layout_id, file CRC, cells */
} pil_banner_t;

/* The qemu machines of the ports, NULL-terminated: mps2-an386 (the default),
 * netduinoplus2 (STM32F405), virt (RISC-V). */
extern const char *const pil_machines[];

/* Start qemu -M pil_machines[machine] on image elf (SIGPIPE ignored from here on).
 * 0, or PIL_E_START. */
int pil_link_start(pil_link_t *l, const char *qemu, int machine, const char *elf);

/* Read the banner into b; the line read is left in line (cap bytes). PIL_OK,
 * PIL_E_SILENT, or PIL_E_PROTOCOL when the line is not a banner. */
int pil_link_banner(pil_link_t *l, pil_banner_t *b, char *line, size_t cap);

/* "R" -> "OK". PIL_OK, PIL_E_SILENT or PIL_E_PROTOCOL. */
int pil_link_reset(pil_link_t *l);

/* One control step: send the joint readings x, receive tf = {tau0 bits, tau1 bits,
 * [tau2 bits,] flags}.
 * The line received is left in line (cap bytes). PIL_OK, PIL_E_SILENT, or
 * PIL_E_PROTOCOL when the answer is not a "T" line. */
int pil_link_step(pil_link_t *l, const float x[RLARM_STATE], uint32_t tf[PIL_WORDS],
                  char *line, size_t cap);

/* A goal image's destination: "D dx dy" -> "OK". PIL_OK, PIL_E_SILENT, or
 * PIL_E_PROTOCOL when the firmware refused it ("E") or answered something else. */
int pil_link_dest(pil_link_t *l, const float d[2]);

/* One on-line learning step (ctrl_learn_step on a learn image): x, the reward r
 * and the trial's end code (AGENT_*); returns as pil_link_step. */
int pil_link_learn(pil_link_t *l, const float x[RLARM_STATE], float r, int end,
                   uint32_t tf[PIL_WORDS], char *line, size_t cap);

/* "W" -> "W crc": ctrl_crc32 over the learn image's RAM weight table (its bytes, as
 * the host's little-endian floats). 0, -1 when no answer came, -2 when the line
 * (left in line) is not a "W" line. */
int pil_link_weights(pil_link_t *l, uint32_t *crc, char *line, size_t cap);

/* Send "Q", close the pipes, wait for qemu (killed after 2 s). 1 when qemu exited
 * with status 0, else 0. */
int pil_link_stop(pil_link_t *l);

/* CRC-32 of the layout as tools/rlarm_export.py's RLARM_TABLES_LAYOUT_ID (goal
 * builds: with the goal geometry g; not read in the others, may be NULL). */
uint32_t pil_layout_id(const cmac_layout_t *L, const goal_geom_t *g);

/* The CRC-32 stored at the end of a tables file. 0, or -1. */
int pil_file_crc(const char *path, uint32_t *crc);

#endif /* RLARM_PIL_LINK_H */
