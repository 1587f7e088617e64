/* progress.h - a one-line progress display on a terminal; silent otherwise. */
#ifndef RLARM_PROGRESS_H
#define RLARM_PROGRESS_H

/* Show "\r<text>" on stderr when stderr is a terminal (printf-style). */
void progress_show(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* End the progress line (a newline) if one was shown. */
void progress_done(void);

#endif /* RLARM_PROGRESS_H */
