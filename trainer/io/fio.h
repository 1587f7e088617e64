/*
 * fio.h - every byte the trainer writes goes through here: checked writes, flushes,
 * fsyncs, renames and closes, atomic replacement of whole files, the run folder's
 * lock, and inputs opened only when they are regular files.
 *
 * A failure is remembered with the file's name and errno and reported as one line,
 * "PATH: cannot write: No space left on device"; an atomic file that failed never
 * replaces the old one (its temporary file is removed).
 *
 * Fault injection (SQLite's way): built with -DRLARM_FAULT_INJECT=1 (build/rlarm-fi,
 * `make check-faults`), the environment variable RLARM_FI = [OP:]N[+] makes the Nth
 * I/O call of kind OP (write, fsync, rename, close, open, mkdir, unlink; any kind when
 * OP is left out) fail,
 * once, or with "+" that one and every later one; writes fail with ENOSPC, the others
 * with EIO. RLARM_FI_REPORT = FILE gets "calls C fired F" at exit. That build counts
 * fsyncs but does not wait for the disk (it tests reactions, not durability). The
 * normal build has none of this.
 */
#ifndef RLARM_FIO_H
#define RLARM_FIO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "io/path.h"

/* The checked system calls: 0 (open: the descriptor), or -1 with errno set
 * (write_all: every byte or -1). Unchecked clean-up calls (removing a stale
 * temporary file) call unlink itself: a failure there changes nothing. */
int fio_write_all(int fd, const void *p, size_t n);
int fio_fsync(int fd);
int fio_close(int fd);
int fio_rename(const char *from, const char *to);
int fio_open_fd(const char *path, int flags, unsigned mode); /* open(2) */
int fio_mkdir(const char *path);                             /* mode 0755 */
int fio_unlink(const char *path);
/* fsync the folder holding path (a rename in it survives a power cut); a file
 * system that cannot sync folders (EINVAL) is not an error. */
int fio_sync_dir(const char *path);

#define FIO_ATOMIC 0 /* a temporary file renamed over path by fio_commit */
#define FIO_APPEND 1 /* path itself, appended to (the training log) */

/* A buffered output file. */
typedef struct {
    int fd;                  /* -1 when not open */
    int mode;                /* FIO_ATOMIC or FIO_APPEND */
    int err;                 /* errno of the first failure, 0 while all is well */
    const char *what;        /* the call that failed first */
    char path[IO_PATH_MAX];  /* the file's name */
    char tmp[IO_PATH_MAX];   /* FIO_ATOMIC: the temporary file (PATH.tmp.PID) */
    uint64_t bytes;          /* bytes given to the file since it was opened */
    uint32_t crc;            /* FIO_APPEND: CRC-32 of those bytes (the log's, which a
                                checkpoint records); FIO_ATOMIC: 0 (not needed) */
    size_t n;                /* bytes in buf */
    char buf[16384];         /* not yet written */
} fio_file_t;

/* Open path (FIO_ATOMIC: PATH.tmp.PID, created empty; FIO_APPEND: path, which must
 * exist). 0, or -1 with the message in err. */
int fio_open(fio_file_t *f, const char *path, int mode, char *err, size_t errlen);

/* Buffer bytes or formatted text; a failure is kept for the next check. */
void fio_put(fio_file_t *f, const void *p, size_t n);
void fio_printf(fio_file_t *f, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Write the buffer out (flush), and fsync too when sync != 0. 0, or -1 with err. */
int fio_flush(fio_file_t *f, int sync, char *err, size_t errlen);

/* Finish: flush, fsync, close; FIO_ATOMIC then renames over path and syncs the
 * folder. On any failure (now or earlier) the temporary file is removed, the old
 * path is untouched, and err says which file and why. 0, or -1. */
int fio_commit(fio_file_t *f, char *err, size_t errlen);

/* Give up: close, and remove the temporary file of FIO_ATOMIC. */
void fio_abort(fio_file_t *f);

/* Write a whole file atomically from memory. 0, or -1 with err. */
int fio_write_file(const char *path, const void *p, size_t n, char *err, size_t errlen);

/* Take the exclusive lock of run folder dir (flock on DIR/rlarm.lock, created if
 * missing), without waiting; it lasts until fio_unlock or the end of the process
 * (a killed process loses it). The fd (>= 0), or -1 with err (another process
 * holds it, or the lock file cannot be made). */
int fio_lock_dir(const char *dir, char *err, size_t errlen);

/* Release a lock of fio_lock_dir (fd < 0: nothing). */
void fio_unlock(int fd);

/* Open path for reading only if it is a regular file (a FIFO, a device or a folder
 * is refused before anything is read: none can block or run for ever). The stream,
 * or NULL with err ("PATH: cannot open: ...", "PATH: not a regular file (a FIFO)"). */
FILE *fio_open_read(const char *path, const char *mode, char *err, size_t errlen);

/* Is line buf[0..*n) (as getline read it, newline included) clean text? NULL when
 * it is, else why not: a NUL byte, a CR that is not the CR of a CR LF ending (a
 * file with old Mac line endings), another control byte or a byte beyond ASCII,
 * each named by its column and value, never printed raw. first != 0 for a file's
 * first line: a UTF-8 byte-order mark there is removed (*n shrinks). */
const char *fio_text_line(char *buf, size_t *n, int first, char *why, size_t whylen);

#endif /* RLARM_FIO_H */
