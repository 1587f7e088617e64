/* fio.c - checked and atomic output, the run folder's lock, regular-file input
 * (see fio.h). */
#include "io/fio.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rlarm_ctrl.h"

#ifndef RLARM_FAULT_INJECT
#define RLARM_FAULT_INJECT 0
#endif

/* ---- fault injection -------------------------------------------------------- */

enum { OP_WRITE, OP_FSYNC, OP_RENAME, OP_CLOSE, OP_OPEN, OP_MKDIR, OP_UNLINK, OP_ANY };

#if RLARM_FAULT_INJECT
static struct {
    int ready;            /* RLARM_FI read */
    int op;               /* OP_* counted */
    unsigned long at;     /* the call that fails (1-based); 0: none */
    int sticky;           /* every call from `at` on fails */
    unsigned long calls;  /* calls counted so far */
    unsigned long fired;  /* calls made to fail */
} fi;

static void fi_report(void)
{
    const char *path = getenv("RLARM_FI_REPORT");
    if (!path)
        return;
    char line[96];
    const int n = snprintf(line, sizeof line, "calls %lu fired %lu\n", fi.calls, fi.fired);
    const int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        if (write(fd, line, (size_t)n) != n) { /* a test's report: nothing to do */
        }
        close(fd);
    }
}

static void fi_setup(void)
{
    static const char *const names[] = {"write:", "fsync:", "rename:", "close:",
                                        "open:", "mkdir:", "unlink:"};
    fi.ready = 1;
    fi.op = OP_ANY;
    atexit(fi_report);
    const char *s = getenv("RLARM_FI");
    if (!s)
        return;
    for (int k = 0; k < OP_ANY; k++)
        if (!strncmp(s, names[k], strlen(names[k]))) {
            fi.op = k;
            s += strlen(names[k]);
        }
    char *end;
    fi.at = strtoul(s, &end, 10);
    fi.sticky = *end == '+';
}

/* Should this call of kind op fail? Sets errno when it should. */
static int fi_fail(int op)
{
    if (!fi.ready)
        fi_setup();
    if (fi.op != OP_ANY && fi.op != op)
        return 0;
    fi.calls++;
    if (fi.at == 0 || fi.calls < fi.at || (fi.calls > fi.at && !fi.sticky))
        return 0;
    fi.fired++;
    errno = op == OP_WRITE ? ENOSPC : EIO;
    return 1;
}
#else
static int fi_fail(int op)
{
    (void)op;
    return 0;
}
#endif

/* ---- checked calls ------------------------------------------------------------ */

int fio_write_all(int fd, const void *p, size_t n)
{
    const unsigned char *b = p;
    while (n > 0) {
        if (fi_fail(OP_WRITE))
            return -1;
        const ssize_t w = write(fd, b, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        b += w;
        n -= (size_t)w;
    }
    return 0;
}

int fio_fsync(int fd)
{
    if (fi_fail(OP_FSYNC))
        return -1;
    /* The injection build tests what the program does when a call fails, not
     * durability: it skips the real fsync, which would make a walk over hundreds
     * of runs wait on the disk. */
    return RLARM_FAULT_INJECT ? 0 : fsync(fd);
}

int fio_close(int fd)
{
    if (fi_fail(OP_CLOSE)) {
        const int e = errno;
        close(fd); /* the descriptor is gone either way, as after a real failure */
        errno = e;
        return -1;
    }
    return close(fd);
}

int fio_rename(const char *from, const char *to)
{
    return fi_fail(OP_RENAME) ? -1 : rename(from, to);
}

int fio_open_fd(const char *path, int flags, unsigned mode)
{
    return fi_fail(OP_OPEN) ? -1 : open(path, flags, (mode_t)mode);
}

int fio_mkdir(const char *path)
{
    return fi_fail(OP_MKDIR) ? -1 : mkdir(path, 0755);
}

int fio_unlink(const char *path)
{
    return fi_fail(OP_UNLINK) ? -1 : unlink(path);
}

int fio_sync_dir(const char *path)
{
    char dir[IO_PATH_MAX];
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    const int fd = fio_open_fd(dir, O_RDONLY, 0);
    if (fd < 0)
        return -1;
    int rc = fio_fsync(fd);
    if (rc != 0 && errno == EINVAL)
        rc = 0; /* this file system does not sync folders */
    const int e = errno;
    close(fd);
    errno = e;
    return rc;
}

/* ---- buffered files ------------------------------------------------------------- */

static void set_err(fio_file_t *f, const char *what)
{
    if (!f->err) {
        f->err = errno ? errno : EIO;
        f->what = what;
    }
}

static int report(const fio_file_t *f, char *err, size_t errlen)
{
    snprintf(err, errlen, "%s: cannot %s: %s", f->path, f->what, strerror(f->err));
    return -1;
}

int fio_open(fio_file_t *f, const char *path, int mode, char *err, size_t errlen)
{
    f->fd = -1;
    f->mode = mode;
    f->err = 0;
    f->what = "write";
    f->bytes = 0;
    f->crc = 0;
    f->n = 0;
    f->tmp[0] = '\0';
    if (snprintf(f->path, sizeof f->path, "%s", path) >= (int)sizeof f->path) {
        snprintf(err, errlen, "%.60s...: path too long", path);
        return -1;
    }
    const char *name = path;
    if (mode == FIO_ATOMIC) {
        snprintf(f->tmp, sizeof f->tmp, "%s.tmp.%ld", path, (long)getpid());
        name = f->tmp;
        f->fd = fio_open_fd(name, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    } else {
        f->fd = fio_open_fd(name, O_WRONLY | O_APPEND, 0);
    }
    if (f->fd < 0) {
        f->tmp[0] = '\0';
        snprintf(err, errlen, "%s: cannot open for writing: %s", name, strerror(errno));
        return -1;
    }
    return 0;
}

static void drain(fio_file_t *f)
{
    if (f->n > 0 && !f->err && fio_write_all(f->fd, f->buf, f->n) != 0)
        set_err(f, "write");
    f->n = 0;
}

void fio_put(fio_file_t *f, const void *p, size_t n)
{
    const char *b = p;
    /* only the log's CRC is recorded (a checkpoint's run record): the tables' own is
     * in their bytes already, and the CRC costs more than the writing */
    if (f->mode == FIO_APPEND)
        f->crc = ctrl_crc32(f->crc, p, n);
    f->bytes += n;
    while (n > 0) {
        if (f->n == sizeof f->buf)
            drain(f);
        const size_t k = n < sizeof f->buf - f->n ? n : sizeof f->buf - f->n;
        memcpy(f->buf + f->n, b, k);
        f->n += k;
        b += k;
        n -= k;
    }
}

void fio_printf(fio_file_t *f, const char *fmt, ...)
{
    char line[2048];
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof line) {
        errno = EOVERFLOW;
        set_err(f, "format a line of");
        return;
    }
    fio_put(f, line, (size_t)n);
}

int fio_flush(fio_file_t *f, int sync, char *err, size_t errlen)
{
    drain(f);
    if (sync && !f->err && fio_fsync(f->fd) != 0)
        set_err(f, "fsync");
    return f->err ? report(f, err, errlen) : 0;
}

int fio_commit(fio_file_t *f, char *err, size_t errlen)
{
    if (f->fd < 0)
        return snprintf(err, errlen, "%s: not open", f->path), -1;
    (void)fio_flush(f, 1, err, errlen);
    if (fio_close(f->fd) != 0)
        set_err(f, "close");
    f->fd = -1;
    if (f->mode == FIO_ATOMIC && !f->err) {
        if (fio_rename(f->tmp, f->path) != 0)
            set_err(f, "rename");
        else if (fio_sync_dir(f->path) != 0)
            set_err(f, "sync the folder of");
        else
            f->tmp[0] = '\0';
    }
    if (f->err) {
        fio_abort(f);
        return report(f, err, errlen);
    }
    return 0;
}

void fio_abort(fio_file_t *f)
{
    if (f->fd >= 0)
        close(f->fd);
    f->fd = -1;
    if (f->tmp[0])
        unlink(f->tmp);
    f->tmp[0] = '\0';
}

int fio_write_file(const char *path, const void *p, size_t n, char *err, size_t errlen)
{
    static fio_file_t f; /* 16 KB: not on the stack */
    if (fio_open(&f, path, FIO_ATOMIC, err, errlen) != 0)
        return -1;
    fio_put(&f, p, n);
    return fio_commit(&f, err, errlen);
}

/* ---- the run folder's lock ---------------------------------------------------------- */

int fio_lock_dir(const char *dir, char *err, size_t errlen)
{
    char path[IO_PATH_MAX];
    snprintf(path, sizeof path, "%s/rlarm.lock", dir);
    const int fd = fio_open_fd(path, O_RDWR | O_CREAT, 0644);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot open the run folder's lock: %s", path, strerror(errno));
        return -1;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int e = errno;
        close(fd);
        if (e == EWOULDBLOCK)
            snprintf(err, errlen, "%s: in use by another rlarm process (it holds %s)", dir, path);
        else
            snprintf(err, errlen, "%s: cannot lock: %s", path, strerror(e));
        return -1;
    }
    return fd;
}

void fio_unlock(int fd)
{
    if (fd >= 0)
        close(fd); /* closing the only descriptor releases the flock */
}

/* ---- input ----------------------------------------------------------------------------- */

static const char *file_type(mode_t m)
{
    return S_ISDIR(m) ? "a folder" : S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device"
           : S_ISBLK(m) ? "a block device" : S_ISSOCK(m) ? "a socket" : "not a plain file";
}

FILE *fio_open_read(const char *path, const char *mode, char *err, size_t errlen)
{
    /* O_NONBLOCK: opening a FIFO without a writer returns at once instead of waiting;
     * fstat then refuses it before any read. */
    const int fd = fio_open_fd(path, O_RDONLY | O_NONBLOCK, 0);
    struct stat sb;
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    if (fstat(fd, &sb) != 0) {
        snprintf(err, errlen, "%s: cannot stat: %s", path, strerror(errno));
        close(fd);
        return NULL;
    }
    if (!S_ISREG(sb.st_mode)) {
        snprintf(err, errlen, "%s: not a regular file (%s)", path, file_type(sb.st_mode));
        close(fd);
        return NULL;
    }
    const int fl = fcntl(fd, F_GETFL);
    FILE *f = fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0 ? NULL : fdopen(fd, mode);
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        close(fd);
    }
    return f;
}

const char *fio_text_line(char *buf, size_t *n, int first, char *why, size_t whylen)
{
    if (first && *n >= 3 && !memcmp(buf, "\xEF\xBB\xBF", 3)) {
        memmove(buf, buf + 3, *n - 2); /* the terminating NUL too */
        *n -= 3;
    }
    for (size_t i = 0; i < *n; i++) {
        const unsigned char c = (unsigned char)buf[i];
        const int end = (c == '\n' && i + 1 == *n) ||
                        (c == '\r' && i + 2 == *n && buf[i + 1] == '\n') ||
                        (c == '\r' && i + 1 == *n);
        if (c == '\t' || (c >= 0x20 && c < 0x7F) || end)
            continue;
        if (c == '\0')
            snprintf(why, whylen, "holds a NUL byte at column %zu (allowed: text)", i + 1);
        else if (c == '\r')
            snprintf(why, whylen, "holds a CR at column %zu inside the line (CR-only line "
                                  "endings? allowed: LF or CR LF)", i + 1);
        else
            snprintf(why, whylen, "holds byte 0x%02X at column %zu (allowed: ASCII text%s)", c,
                     i + 1, first && i == 0 && c == 0xEF ? "; a UTF-8 byte-order mark only at "
                                                           "the start" : "");
        return why;
    }
    return NULL;
}
