/* xtarget_host.c - the determinism probe on the host, to standard output. */
#include <stdio.h>

#include "xtarget.h"

static void emit(const char *line)
{
    fputs(line, stdout);
}

int main(void)
{
    xtarget_probe(emit);
    return fflush(stdout) == 0 ? 0 : 1;
}
