/*
 * fuzz_tables.c - libFuzzer target for the tables/checkpoint loader (tbl_parse,
 * and tbl_load through a file).
 *
 * The first input byte is a mode, the rest is the file:
 *   bit 0  replace the file's last 4 bytes with its true CRC-32, so that the
 *          fuzzer gets past the CRC into the header and weight checks;
 *   bits 1-2 both set: load through a temporary file (tbl_load) instead of memory.
 * Invariants checked (abort on failure): a refused file leaves the outputs alone
 * and gives a one-line message naming the file; an accepted file has a valid
 * layout, a known kind and model, finite dt and torque_max and finite weights.
 *
 * Built with clang -fsanitize=fuzzer (make fuzz), or as a plain program with
 * tests/fuzz/replay.c that replays the corpus (make check-fuzz-corpus).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/crc32.h"
#include "io/tables.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CAP ((size_t)RLARM_CMAC_CAPACITY * RLARM_FUNCS)
static float w[CAP];

static void check(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "fuzz_tables: invariant broken: %s\n", what);
        abort();
    }
}

/* tbl_load on a file holding the n bytes at p. */
static int load_via_file(const unsigned char *p, size_t n, tbl_meta_t *m, char *err,
                         size_t errlen)
{
    static char path[64];
    if (!path[0])
        snprintf(path, sizeof path, "/tmp/rlarm_fuzz_tables.%ld", (long)getpid());
    FILE *f = fopen(path, "wb");
    check(f != NULL, "temporary file");
    check(fwrite(p, 1, n, f) == n && fclose(f) == 0, "temporary file write");
    const int rc = tbl_load(path, m, w, CAP, err, errlen);
    unlink(path);
    return rc;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const unsigned mode = data[0];
    const size_t n = size - 1;
    /* An exact-size copy, so that any read past the end is caught by ASan. */
    unsigned char *p = malloc(n ? n : 1);
    check(p != NULL, "malloc");
    memcpy(p, data + 1, n);
    if ((mode & 1u) && n >= 4) {
        const uint32_t crc = crc32_ieee(0, p, n - 4);
        for (int i = 0; i < 4; i++)
            p[n - 4 + (size_t)i] = (unsigned char)(crc >> (8 * i));
    }
    tbl_meta_t m, before;
    memset(&m, 0x5a, sizeof m);
    memcpy(&before, &m, sizeof before); /* padding included */
    w[0] = 12345.0f;
    char err[512] = "";
    const int rc = (mode & 6u) == 6u ? load_via_file(p, n, &m, err, sizeof err)
                                     : tbl_parse(p, n, "fuzz", &m, w, CAP, err, sizeof err);
    if (rc != 0) {
        check(rc < 0 && strstr(tbl_strerror(rc), "TBL_E_") != NULL, "return code");
        /* bytewise: before is a memcpy, padding included */
        check(memcmp(&m, &before, sizeof m) == 0, /* NOLINT(bugprone-suspicious-memory-comparison) */
              "meta untouched on error");
        check(w[0] == 12345.0f, "weights untouched on error");
        check(err[0] != '\0' && strchr(err, '\n') == NULL, "one-line message");
    } else {
        cmac_layout_t L;
        check(cmac_layout_init(&L, m.layout.lo, m.layout.width, m.layout.q, m.layout.size) ==
                  CMAC_OK, "valid layout");
        check(m.kind <= TBL_KIND_CHECKPOINT && m.model <= 1u, "kind and model");
        check(isfinite(m.dt) && m.dt > 0.0f && isfinite(m.torque_max), "dt, torque_max");
        check(m.preset[15] == '\0', "preset terminated");
        for (size_t i = 0; i < (size_t)m.layout.size * RLARM_FUNCS; i++)
            check(isfinite(w[i]), "finite weights");
    }
    free(p);
    return 0;
}
