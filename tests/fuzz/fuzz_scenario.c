/*
 * fuzz_scenario.c - libFuzzer target for the scenario reader (scn_load).
 *
 * The input is the scenario file; it is written to a temporary file and read
 * over the default scenario. Invariants checked (abort on failure): a refused
 * file leaves the scenario unchanged and gives one line naming the file; an
 * accepted one passes scn_validate and hashes.
 *
 * Built with clang -fsanitize=fuzzer (make fuzz), or as a plain program with
 * tests/fuzz/replay.c that replays the corpus (make check-fuzz-corpus).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/scenario_file.h"
#include "sim/scenario.h"
#include "sim/scenario_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "fuzz_scenario: invariant broken: %s\n", what);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[64];
    if (!path[0])
        snprintf(path, sizeof path, "/tmp/rlarm_fuzz_scenario.%ld", (long)getpid());
    FILE *f = fopen(path, "wb");
    check(f != NULL, "temporary file");
    check(fwrite(data, 1, size, f) == size && fclose(f) == 0, "temporary file write");

    scenario_t s, before;
    scn_default(&s);
    memcpy(&before, &s, sizeof before); /* padding included */
    char err[512] = "";
    const int rc = scn_load(&s, path, err, sizeof err);
    unlink(path);
    if (rc != 0) {
        check(rc == -1, "return code");
        /* bytewise: before is a memcpy, padding included */
        check(memcmp(&s, &before, sizeof s) == 0, /* NOLINT(bugprone-suspicious-memory-comparison) */
              "scenario untouched on error");
        check(strncmp(err, path, strlen(path)) == 0, "message names the file");
        check(strchr(err, '\n') == NULL, "one-line message");
    } else {
        char err2[512];
        check(scn_validate(&s, err2, sizeof err2) == 0, "accepted scenario validates");
        (void)scn_hash(&s);
    }
    return 0;
}
