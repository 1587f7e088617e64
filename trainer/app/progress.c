/* progress.c - see progress.h. */
#include "app/progress.h"

#include <stdarg.h>
#include <stdio.h>
#include <unistd.h>

static int shown;

void progress_show(const char *fmt, ...)
{
    if (!isatty(STDERR_FILENO))
        return;
    va_list ap;
    fputs("\r\033[K", stderr); /* carriage return, clear to end of line */
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fflush(stderr);
    shown = 1;
}

void progress_done(void)
{
    if (shown)
        fputc('\n', stderr);
    shown = 0;
}
