/* tables.c - the tables/checkpoint file (format in tables.h). */
#include "io/tables.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/core_status.h"
#include "io/crc32.h"
#include "io/scenario_file.h"

/* ---- little-endian byte buffer ------------------------------------------ */

typedef struct {
    unsigned char *p; /* buffer */
    size_t n, cap;    /* bytes used, bytes available */
    int bad;          /* 1 after a read past the end */
} buf_t;

static void put_u32(buf_t *b, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        b->p[b->n++] = (unsigned char)(v >> (8 * i));
}

static void put_u64(buf_t *b, uint64_t v)
{
    put_u32(b, (uint32_t)v);
    put_u32(b, (uint32_t)(v >> 32));
}

static void put_f32(buf_t *b, float f)
{
    uint32_t v;
    memcpy(&v, &f, 4);
    put_u32(b, v);
}

static uint32_t get_u32(buf_t *b)
{
    if (b->n + 4 > b->cap) {
        b->bad = 1;
        return 0;
    }
    uint32_t v = 0;
    for (int i = 0; i < 4; i++)
        v |= (uint32_t)b->p[b->n++] << (8 * i);
    return v;
}

static uint64_t get_u64(buf_t *b)
{
    const uint64_t lo = get_u32(b);
    return lo | (uint64_t)get_u32(b) << 32;
}

static float get_f32(buf_t *b)
{
    const uint32_t v = get_u32(b);
    float f;
    memcpy(&f, &v, 4);
    return f;
}

/* Bytes of the header (everything before the weights), term by term as tables.h
 * lists the fields: magic; version, kind, joints, K, functions, size, hashed; lo,
 * width, q; preset; scenario hash, model, dt, torque_max; 8 learning constants;
 * queue_len; seed; cycles; PRNG state, inc, spare, has_spare. 188 bytes for J = 2. */
static size_t header_bytes(void)
{
    return 8 + 4 * 7 + 4 * 3 * RLARM_INPUTS + 16 + 4 * 4 + 4 * 8 + 4 + 8 + 4 + 8 + 8 + 4 + 4;
}

static void put_header(buf_t *b, const tbl_meta_t *m)
{
    const cmac_layout_t *L = &m->layout;
    const learner_params_t *p = &m->params;
    memcpy(b->p + b->n, TBL_MAGIC, 8); /* with its NUL */
    b->n += 8;
    put_u32(b, TBL_VERSION);
    put_u32(b, m->kind);
    put_u32(b, RLARM_JOINTS);
    put_u32(b, RLARM_CMAC_K);
    put_u32(b, RLARM_FUNCS);
    put_u32(b, L->size);
    put_u32(b, L->hashed);
    for (int i = 0; i < RLARM_INPUTS; i++)
        put_f32(b, L->lo[i]);
    for (int i = 0; i < RLARM_INPUTS; i++)
        put_f32(b, L->width[i]);
    for (int i = 0; i < RLARM_INPUTS; i++)
        put_u32(b, L->q[i]);
    memset(b->p + b->n, 0, 16);
    memcpy(b->p + b->n, m->preset, strnlen(m->preset, 15));
    b->n += 16;
    put_u32(b, m->scenario_hash);
    put_u32(b, m->model);
    put_f32(b, m->dt);
    put_f32(b, m->torque_max);
    const float f[8] = {p->alpha,      p->beta,      p->lambda,    p->gamma,
                        p->sigma_init, p->sigma_min, p->sigma_max, p->mu_max};
    for (int i = 0; i < 8; i++)
        put_f32(b, f[i]);
    put_u32(b, p->queue_len);
    put_u64(b, m->seed);
    put_u32(b, m->cycles);
    put_u64(b, m->prng.state);
    put_u64(b, m->prng.inc);
    put_f32(b, m->prng.spare);
    put_u32(b, m->prng.has_spare);
}

const char *tbl_strerror(int status)
{
    static const char *const name[] = {
        [-TBL_OK] = "TBL_OK",
        [-TBL_E_IO] = "TBL_E_IO (cannot open, read, write or rename the file)",
        [-TBL_E_NOMEM] = "TBL_E_NOMEM (out of memory)",
        [-TBL_E_FORMAT] = "TBL_E_FORMAT (not a tables file of this version, or truncated)",
        [-TBL_E_CRC] = "TBL_E_CRC (CRC-32 mismatch: corrupted)",
        [-TBL_E_LAYOUT] = "TBL_E_LAYOUT (joints, K, functions, layout or size not this build's)",
        [-TBL_E_VALUE] = "TBL_E_VALUE (a weight or header number out of range)",
        [-TBL_E_SCENARIO] = "TBL_E_SCENARIO (the scenario file is bad or not the tables')",
    };
    const int k = -status;
    return k >= 0 && k < (int)(sizeof name / sizeof name[0]) ? name[k] : "unknown status";
}

static int fail(char *err, size_t errlen, tbl_status_t code, const char *path, const char *what)
{
    snprintf(err, errlen, "%s: %s", path, what);
    return code;
}

/* Write all n bytes to fd. */
static int write_all(int fd, const unsigned char *p, size_t n)
{
    while (n > 0) {
        const ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* fsync the folder holding path, best effort (some file systems refuse it). */
static void sync_dir(const char *path)
{
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    const int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

/* Index of the first non-finite float of w[0..n), or n. */
static size_t first_nonfinite(const float *w, size_t n)
{
    size_t i = 0;
    while (i < n && isfinite(w[i]))
        i++;
    return i;
}

int tbl_save(const char *path, const tbl_meta_t *meta, const float *w, char *err, size_t errlen)
{
    const size_t nw = (size_t)meta->layout.size * RLARM_FUNCS;
    const size_t bad = first_nonfinite(w, nw);
    if (bad < nw) {
        snprintf(err, errlen, "%s: weight %zu (cell %zu, function %zu) is not finite: the "
                 "learner diverged; not written", path, bad, bad / RLARM_FUNCS, bad % RLARM_FUNCS);
        return TBL_E_VALUE;
    }
    buf_t b = {NULL, 0, header_bytes() + 4 * nw + 4, 0};
    b.p = malloc(b.cap);
    if (!b.p)
        return fail(err, errlen, TBL_E_NOMEM, path, "out of memory");
    put_header(&b, meta);
    for (size_t i = 0; i < nw; i++)
        put_f32(&b, w[i]);
    put_u32(&b, crc32_ieee(0, b.p, b.n));

    /* Atomic replace: a crash leaves either the old file or the new one. */
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid()) >= (int)sizeof tmp) {
        free(b.p);
        return fail(err, errlen, TBL_E_IO, path, "path too long");
    }
    const int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int rc = fd < 0 ? -1 : write_all(fd, b.p, b.n);
    if (fd >= 0 && rc == 0)
        rc = fsync(fd);
    if (fd >= 0 && close(fd) != 0)
        rc = -1;
    if (rc == 0)
        rc = rename(tmp, path);
    if (rc == 0)
        sync_dir(path); /* the rename itself survives a power cut */
    free(b.p);
    if (rc != 0) {
        const int e = errno;
        if (fd >= 0)
            unlink(tmp);
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(e));
        return TBL_E_IO;
    }
    return 0;
}

/* The largest file this build can load: a header, a full-capacity table, the CRC. */
static size_t max_file_bytes(void)
{
    return header_bytes() + 4 * (size_t)RLARM_CMAC_CAPACITY * RLARM_FUNCS + 4;
}

/* Read a whole file into a malloc'ed buffer; a file longer than any this build can
 * load is refused after max_file_bytes() + 1 bytes (a FIFO or /dev/zero cannot make
 * it allocate without bound). */
static int read_file(const char *path, buf_t *b, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return TBL_E_IO;
    }
    const size_t cap = max_file_bytes() + 1;
    unsigned char *p = malloc(cap);
    const size_t n = p ? fread(p, 1, cap, f) : 0;
    const int bad = ferror(f);
    fclose(f);
    if (!p || bad || n == cap) {
        free(p);
        return fail(err, errlen, !p ? TBL_E_NOMEM : bad ? TBL_E_IO : TBL_E_LAYOUT, path,
                    !p ? "out of memory" : bad ? "read error" : "file too large for this build");
    }
    b->p = p;
    b->n = 0;
    b->cap = n;
    b->bad = 0;
    return 0;
}

static int parse_header(buf_t *b, tbl_meta_t *m, const char *path, char *err, size_t errlen)
{
    char msg[160];
    if (b->cap < 8 || memcmp(b->p, TBL_MAGIC, 8) != 0)
        return fail(err, errlen, TBL_E_FORMAT, path, "not an rlarm tables file (bad magic)");
    b->n = 8;
    const uint32_t version = get_u32(b);
    if (version != TBL_VERSION) {
        snprintf(msg, sizeof msg, "format version %u, this build reads version %u", version,
                 TBL_VERSION);
        return fail(err, errlen, TBL_E_FORMAT, path, msg);
    }
    m->kind = get_u32(b);
    const uint32_t joints = get_u32(b), k = get_u32(b), funcs = get_u32(b);
    if (b->bad)
        return fail(err, errlen, TBL_E_FORMAT, path, "truncated header");
    if (joints != RLARM_JOINTS || k != RLARM_CMAC_K || funcs != RLARM_FUNCS) {
        snprintf(msg, sizeof msg,
                 "made for %u joints, K = %u, %u functions; this build has %d, %d, %d", joints,
                 k, funcs, RLARM_JOINTS, RLARM_CMAC_K, RLARM_FUNCS);
        return fail(err, errlen, TBL_E_LAYOUT, path, msg);
    }
    if (m->kind != TBL_KIND_TABLES && m->kind != TBL_KIND_CHECKPOINT)
        return fail(err, errlen, TBL_E_FORMAT, path,
                    "unknown kind (allowed: 0 tables, 1 checkpoint)");
    const uint32_t size = get_u32(b), hashed = get_u32(b);
    float lo[RLARM_INPUTS], width[RLARM_INPUTS];
    uint32_t q[RLARM_INPUTS];
    for (int i = 0; i < RLARM_INPUTS; i++)
        lo[i] = get_f32(b);
    for (int i = 0; i < RLARM_INPUTS; i++)
        width[i] = get_f32(b);
    for (int i = 0; i < RLARM_INPUTS; i++)
        q[i] = get_u32(b);
    if (b->bad)
        return fail(err, errlen, TBL_E_FORMAT, path, "truncated header");
    const int lrc = cmac_layout_init(&m->layout, lo, width, q, size);
    if (lrc != CMAC_OK) {
        snprintf(msg, sizeof msg, "invalid CMAC layout: %s", cmac_status_name(lrc));
        return fail(err, errlen, TBL_E_LAYOUT, path, msg);
    }
    if (m->layout.hashed != hashed)
        return fail(err, errlen, TBL_E_LAYOUT, path,
                    "invalid CMAC layout: the hashed flag disagrees with the size");
    if (b->n + 16 > b->cap)
        return fail(err, errlen, TBL_E_FORMAT, path, "truncated header");
    memcpy(m->preset, b->p + b->n, 16);
    m->preset[15] = '\0';
    b->n += 16;
    m->scenario_hash = get_u32(b);
    m->model = get_u32(b);
    m->dt = get_f32(b);
    m->torque_max = get_f32(b);
    learner_params_t *p = &m->params;
    float *f[8] = {&p->alpha,      &p->beta,      &p->lambda,    &p->gamma,
                   &p->sigma_init, &p->sigma_min, &p->sigma_max, &p->mu_max};
    for (int i = 0; i < 8; i++)
        *f[i] = get_f32(b);
    p->queue_len = get_u32(b);
    m->seed = get_u64(b);
    m->cycles = get_u32(b);
    m->prng.state = get_u64(b);
    m->prng.inc = get_u64(b);
    m->prng.spare = get_f32(b);
    m->prng.has_spare = get_u32(b);
    if (b->bad)
        return fail(err, errlen, TBL_E_FORMAT, path, "truncated header");
    const int prc = learner_params_check(p);
    if (prc != LEARNER_OK) {
        snprintf(msg, sizeof msg, "invalid learning parameters: %s", learner_status_name(prc));
        return fail(err, errlen, TBL_E_VALUE, path, msg);
    }
    if ((m->prng.inc & 1u) == 0 || m->prng.has_spare > 1u || !isfinite(m->prng.spare) ||
        m->model > 1u)
        return fail(err, errlen, TBL_E_VALUE, path, "invalid generator state or model");
    if (!(m->dt > 0.0f && isfinite(m->dt)) || !(m->torque_max > 0.0f && isfinite(m->torque_max)))
        return fail(err, errlen, TBL_E_VALUE, path,
                    "invalid dt or torque_max (allowed: finite, > 0)");
    return 0;
}

int tbl_parse(const void *data, size_t len, const char *name, tbl_meta_t *meta, float *w,
              size_t cap, char *err, size_t errlen)
{
    /* The parser reads through buf_t, which never writes; the cast drops const only
     * to share the type with the writer. */
    buf_t b = {(unsigned char *)(uintptr_t)data, 0, len, 0};
    tbl_meta_t m;
    char msg[160];
    /* The CRC first: a file that fails it is reported as corrupted, whatever it says. */
    if (b.cap < header_bytes() + 4) {
        if (b.cap >= 8 && memcmp(b.p, TBL_MAGIC, 8) != 0)
            return fail(err, errlen, TBL_E_FORMAT, name, "not an rlarm tables file (bad magic)");
        snprintf(msg, sizeof msg, "truncated: %zu bytes, shorter than a header (%zu)", b.cap,
                 header_bytes() + 4);
        return fail(err, errlen, TBL_E_FORMAT, name, msg);
    }
    if (crc32_ieee(0, b.p, b.cap - 4) !=
        ((uint32_t)b.p[b.cap - 4] | (uint32_t)b.p[b.cap - 3] << 8 |
         (uint32_t)b.p[b.cap - 2] << 16 | (uint32_t)b.p[b.cap - 1] << 24)) {
        if (memcmp(b.p, TBL_MAGIC, 8) != 0)
            return fail(err, errlen, TBL_E_FORMAT, name, "not an rlarm tables file (bad magic)");
        return fail(err, errlen, TBL_E_CRC, name, "CRC-32 mismatch: truncated or corrupted");
    }
    const int hrc = parse_header(&b, &m, name, err, errlen);
    if (hrc != 0)
        return hrc;
    const size_t nw = (size_t)m.layout.size * RLARM_FUNCS;
    if (b.n + 4 * nw + 4 != b.cap)
        return fail(err, errlen, TBL_E_FORMAT, name, "weights do not match the layout's size");
    if (nw > cap)
        return fail(err, errlen, TBL_E_LAYOUT, name, "table larger than this build's capacity");
    /* Every weight finite before any is copied: a bad file never half-loads. A NaN
     * or an infinity cannot come from a sane trainer (tbl_save refuses them). */
    for (size_t i = 0; i < nw; i++) {
        const float f = get_f32(&b);
        if (!isfinite(f)) {
            snprintf(msg, sizeof msg, "weight %zu (cell %zu, function %zu) is not finite", i,
                     i / RLARM_FUNCS, i % RLARM_FUNCS);
            return fail(err, errlen, TBL_E_VALUE, name, msg);
        }
    }
    b.n -= 4 * nw;
    for (size_t i = 0; i < nw; i++)
        w[i] = get_f32(&b);
    *meta = m;
    return 0;
}

int tbl_load(const char *path, tbl_meta_t *meta, float *w, size_t cap, char *err, size_t errlen)
{
    buf_t b;
    const int frc = read_file(path, &b, err, errlen);
    if (frc != 0)
        return frc;
    const int rc = tbl_parse(b.p, b.cap, path, meta, w, cap, err, errlen);
    free(b.p);
    return rc;
}

int tbl_open(const char *tables, const char *scn_path, scenario_t *scn, tbl_meta_t *meta,
             float *w, size_t cap, char *err, size_t errlen)
{
    scn_default(scn);
    if (scn_path && scn_load(scn, scn_path, err, errlen) != 0)
        return TBL_E_SCENARIO;
    const int rc = tbl_load(tables, meta, w, cap, err, errlen);
    if (rc != 0)
        return rc;
    scn->model = (arm_model_t)meta->model;
    if (meta->scenario_hash != (uint32_t)scn_hash(scn))
        return fail(err, errlen, TBL_E_SCENARIO, tables,
                    "trained for another scenario (pass its --scenario)");
    return 0;
}
