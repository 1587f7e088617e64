/*
 * replay.c - run a fuzz target's entry point on files, without libFuzzer: the
 * regression corpus as a plain program (make check-fuzz-corpus, any compiler).
 * usage: replay_<target> FILE...   exits non-zero if a file cannot be read; a
 * broken invariant aborts, as under the fuzzer.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
    static uint8_t buf[1 << 22];
    for (int i = 1; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        if (!f) {
            fprintf(stderr, "replay: cannot open %s\n", argv[i]);
            return 1;
        }
        const size_t n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        /* An exact-size heap copy, so that ASan sees reads past the end. */
        uint8_t *p = malloc(n ? n : 1);
        if (!p)
            return 1;
        for (size_t k = 0; k < n; k++)
            p[k] = buf[k];
        LLVMFuzzerTestOneInput(p, n);
        free(p);
    }
    printf("replay: %d inputs, no failure\n", argc - 1);
    return 0;
}
