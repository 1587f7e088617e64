/* numlist.c - see numlist.h. */
#include "io/numlist.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

int numlist_parse(const char *text, int n, int spaces, double *out)
{
    const char *p = text;
    for (int k = 0; k < n; k++) {
        char *end;
        errno = 0;
        const double v = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(v))
            return -1;
        while (spaces && (*end == ' ' || *end == '\t'))
            end++;
        if (*end != (k + 1 < n ? ',' : '\0'))
            return -1;
        out[k] = v;
        p = end + 1;
    }
    return 0;
}
