/*
 * pil_link.h - the host end of the processor-in-the-loop link: qemu-system-arm
 * -M mps2-an386 runs a firmware image with its UART0 on qemu's stdio (our pipes).
 *
 * The protocol (firmware/port/mps2-an386/pil_main.c), one line each way:
 *   firmware: "RLARM-PIL 1 fmt=F layout=L crc=C size=N ..." once at start (hex)
 *   host "R"                 -> "OK"             a new trial (ctrl_reset)
 *   host "S x0 x1 x2 x3"     -> "T tau0 tau1 flags"   one control step: the hex of
 *                                                the float bits in and out
 *   host "Q"                                     quit (qemu exits 0)
 */
#ifndef RLARM_PIL_LINK_H
#define RLARM_PIL_LINK_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>
#include "rlarm_cmac.h"

#define PIL_TIMEOUT_MS 20000 /* longest wait for one line from the firmware */
/* words of a "T" answer: the torques' bits, then the flags (three joints: 4) */
#define PIL_WORDS (RLARM_JOINTS + 1)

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

/* Start qemu on image elf (SIGPIPE ignored from here on). 0, or -1. */
int pil_link_start(pil_link_t *l, const char *qemu, const char *elf);

/* Read the banner into b; the line read is left in line (cap bytes). 0, -1 when no
 * line came (timeout, EOF), -2 when the line is not a banner. */
int pil_link_banner(pil_link_t *l, pil_banner_t *b, char *line, size_t cap);

/* "R" -> "OK". 0, or -1. */
int pil_link_reset(pil_link_t *l);

/* One control step: send the inputs x, receive tf = {tau0 bits, tau1 bits, [tau2 bits,]
 * flags}.
 * The line received is left in line (cap bytes). 0, -1 when no answer came, -2 when
 * the answer is not a "T" line. */
int pil_link_step(pil_link_t *l, const float x[RLARM_INPUTS], uint32_t tf[PIL_WORDS],
                  char *line, size_t cap);

/* Send "Q", close the pipes, wait for qemu (killed after 2 s). 1 when qemu exited
 * with status 0, else 0. */
int pil_link_stop(pil_link_t *l);

/* CRC-32 of the layout as tools/rlarm_export.py's RLARM_TABLES_LAYOUT_ID. */
uint32_t pil_layout_id(const cmac_layout_t *L);

/* The CRC-32 stored at the end of a tables file. 0, or -1. */
int pil_file_crc(const char *path, uint32_t *crc);

/* The bits of a float, and back. */
uint32_t pil_f2u(float f);
float pil_u2f(uint32_t u);

#endif /* RLARM_PIL_LINK_H */
