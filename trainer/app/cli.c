/* cli.c - argument parsing shared by the subcommands (see cli.h). */
#include "app/cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "rlarm %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return EXIT_BADARG;
}

/* strtod over the whole of text (no trailing junk, no empty string). */
static int parse_full_double(const char *text, char **end, double *out)
{
    errno = 0;
    *out = strtod(text, end);
    return *end != text && errno == 0 && isfinite(*out);
}

int cli_double(const char *cmd, const char *name, const char *text, double lo, double hi,
               double *out)
{
    char *end;
    double v;
    if (!parse_full_double(text, &end, &v) || *end != '\0' || v < lo || v > hi) {
        cli_error(cmd, "%s: '%s' is not a number in [%g, %g]", name, text, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_long(const char *cmd, const char *name, const char *text, long lo, long hi, long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno != 0 || v < lo || v > hi) {
        cli_error(cmd, "%s: '%s' is not an integer in [%ld, %ld]", name, text, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_doubles(const char *cmd, const char *name, const char *text, int n, double lo,
                double hi, double *out)
{
    const char *p = text;
    for (int k = 0; k < n; k++) {
        char *end;
        double v;
        if (!parse_full_double(p, &end, &v) || v < lo || v > hi ||
            *end != (k + 1 < n ? ',' : '\0')) {
            cli_error(cmd, "%s: '%s' is not %d comma-separated numbers in [%g, %g]", name,
                      text, n, lo, hi);
            return -1;
        }
        out[k] = v;
        p = end + 1;
    }
    return 0;
}

const char *cli_value(const char *cmd, int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        cli_error(cmd, "missing value for %s", argv[*i]);
        return NULL;
    }
    *i += 1;
    return argv[*i];
}
