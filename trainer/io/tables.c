/* tables.c - the tables/checkpoint file (format in tables.h). */
#include "io/tables.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/crc32.h"
#include "io/fio.h"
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

/* Bytes of the run record after the weights: a checkpoint's only. */
static size_t run_bytes(uint32_t kind)
{
    return kind == TBL_KIND_CHECKPOINT ? 16 : 0;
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

static int fail(char *err, size_t errlen, const char *path, const char *what)
{
    snprintf(err, errlen, "%s: %s", path, what);
    return -1;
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
        return -1;
    }
    buf_t b = {NULL, 0, header_bytes() + 4 * nw + run_bytes(meta->kind) + 4, 0};
    b.p = malloc(b.cap);
    if (!b.p)
        return fail(err, errlen, path, "out of memory");
    put_header(&b, meta);
    for (size_t i = 0; i < nw; i++)
        put_f32(&b, w[i]);
    if (meta->kind == TBL_KIND_CHECKPOINT) {
        put_u32(&b, meta->run.trials);
        put_u32(&b, meta->run.log_crc);
        put_u64(&b, meta->run.log_bytes);
    }
    put_u32(&b, crc32_ieee(0, b.p, b.n));

    /* Atomic replace: a crash leaves either the old file or the new one. */
    const int rc = fio_write_file(path, b.p, b.n, err, errlen);
    free(b.p);
    return rc;
}

/* The largest file this build can load: a header, a full-capacity table, the CRC. */
static size_t max_file_bytes(void)
{
    return header_bytes() + 4 * (size_t)RLARM_CMAC_CAPACITY * RLARM_FUNCS +
           run_bytes(TBL_KIND_CHECKPOINT) + 4;
}

/* Read a whole file into a malloc'ed buffer; a file longer than any this build can
 * load is refused after max_file_bytes() + 1 bytes (a FIFO or /dev/zero cannot make
 * it allocate without bound). */
static int read_file(const char *path, buf_t *b, char *err, size_t errlen)
{
    FILE *f = fio_open_read(path, "rb", err, errlen);
    if (!f)
        return -1;
    const size_t cap = max_file_bytes() + 1;
    unsigned char *p = malloc(cap);
    const size_t n = p ? fread(p, 1, cap, f) : 0;
    const int bad = ferror(f);
    fclose(f);
    if (!p || bad || n == cap) {
        free(p);
        return fail(err, errlen, path,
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
        return fail(err, errlen, path, "not an rlarm tables file (bad magic)");
    b->n = 8;
    const uint32_t version = get_u32(b);
    if (version != TBL_VERSION) {
        snprintf(msg, sizeof msg, "format version %u, this build reads version %u", version,
                 TBL_VERSION);
        return fail(err, errlen, path, msg);
    }
    m->kind = get_u32(b);
    const uint32_t joints = get_u32(b), k = get_u32(b), funcs = get_u32(b);
    if (b->bad)
        return fail(err, errlen, path, "truncated header");
    if (joints != RLARM_JOINTS || k != RLARM_CMAC_K || funcs != RLARM_FUNCS) {
        snprintf(msg, sizeof msg,
                 "made for %u joints, K = %u, %u functions; this build has %d, %d, %d", joints,
                 k, funcs, RLARM_JOINTS, RLARM_CMAC_K, RLARM_FUNCS);
        return fail(err, errlen, path, msg);
    }
    if (m->kind != TBL_KIND_TABLES && m->kind != TBL_KIND_CHECKPOINT)
        return fail(err, errlen, path, "unknown kind (allowed: 0 tables, 1 checkpoint)");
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
        return fail(err, errlen, path, "truncated header");
    if (cmac_layout_init(&m->layout, lo, width, q, size) != CMAC_OK ||
        m->layout.hashed != hashed)
        return fail(err, errlen, path, "invalid CMAC layout");
    if (b->n + 16 > b->cap)
        return fail(err, errlen, path, "truncated header");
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
        return fail(err, errlen, path, "truncated header");
    if (learner_params_check(p) != LEARNER_OK)
        return fail(err, errlen, path, "invalid learning parameters");
    if ((m->prng.inc & 1u) == 0 || m->prng.has_spare > 1u || !isfinite(m->prng.spare) ||
        m->model > 1u)
        return fail(err, errlen, path, "invalid generator state or model");
    if (!(m->dt > 0.0f && isfinite(m->dt)) || !(m->torque_max > 0.0f && isfinite(m->torque_max)))
        return fail(err, errlen, path, "invalid dt or torque_max (allowed: finite, > 0)");
    return 0;
}

/* Why weight value v of function f breaks the bounds of params p, or NULL. The
 * learner clips each mu weight to [-mu_max/K, mu_max/K] and each sigma weight to
 * [sigma_min/K, sigma_max/K], in float, exactly as computed here. */
static const char *weight_fault(const learner_params_t *p, int f, float v)
{
    const float k = (float)RLARM_CMAC_K;
    if (!isfinite(v))
        return "is not finite";
    if (f >= RLARM_F_MU(0) && f < RLARM_F_SIGMA(0) && !(v >= -p->mu_max / k && v <= p->mu_max / k))
        return "is beyond the file's torque bound mu_max / K";
    if (f >= RLARM_F_SIGMA(0) && !(v >= p->sigma_min / k && v <= p->sigma_max / k))
        return "is outside the file's sigma band [sigma_min / K, sigma_max / K]";
    return NULL;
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
            return fail(err, errlen, name, "not an rlarm tables file (bad magic)");
        snprintf(msg, sizeof msg, "truncated: %zu bytes, shorter than a header (%zu)", b.cap,
                 header_bytes() + 4);
        return fail(err, errlen, name, msg);
    }
    if (crc32_ieee(0, b.p, b.cap - 4) !=
        ((uint32_t)b.p[b.cap - 4] | (uint32_t)b.p[b.cap - 3] << 8 |
         (uint32_t)b.p[b.cap - 2] << 16 | (uint32_t)b.p[b.cap - 1] << 24)) {
        if (memcmp(b.p, TBL_MAGIC, 8) != 0)
            return fail(err, errlen, name, "not an rlarm tables file (bad magic)");
        return fail(err, errlen, name, "CRC-32 mismatch: truncated or corrupted");
    }
    if (parse_header(&b, &m, name, err, errlen) != 0)
        return -1;
    const size_t nw = (size_t)m.layout.size * RLARM_FUNCS;
    if (m.kind == TBL_KIND_CHECKPOINT && b.n + 4 * nw + 4 == b.cap)
        return fail(err, errlen, name, "a checkpoint without its run record (written by an "
                                       "older rlarm): it cannot be resumed safely");
    if (b.n + 4 * nw + run_bytes(m.kind) + 4 != b.cap)
        return fail(err, errlen, name, "weights do not match the layout's size");
    if (nw > cap)
        return fail(err, errlen, name, "table larger than this build's capacity");
    /* Every weight finite and within the bounds the file records before any is
     * copied: a bad file never half-loads. Neither can come from a sane trainer
     * (the learner clips, tbl_save refuses non-finite weights). */
    for (size_t i = 0; i < nw; i++) {
        const float f = get_f32(&b);
        const char *why = weight_fault(&m.params, (int)(i % RLARM_FUNCS), f);
        if (why) {
            snprintf(msg, sizeof msg, "weight %zu (cell %zu, function %zu) %s", i,
                     i / RLARM_FUNCS, i % RLARM_FUNCS, why);
            return fail(err, errlen, name, msg);
        }
    }
    memset(&m.run, 0, sizeof m.run);
    if (m.kind == TBL_KIND_CHECKPOINT) {
        m.run.trials = get_u32(&b);
        m.run.log_crc = get_u32(&b);
        m.run.log_bytes = get_u64(&b);
        if (m.run.trials < 1 || m.run.trials > TBL_MAX_TRIALS || m.run.log_bytes == 0)
            return fail(err, errlen, name, "invalid run record (trials or log size)");
    }
    b.n = header_bytes();
    for (size_t i = 0; i < nw; i++)
        w[i] = get_f32(&b);
    *meta = m;
    return 0;
}

int tbl_load(const char *path, tbl_meta_t *meta, float *w, size_t cap, char *err, size_t errlen)
{
    buf_t b;
    if (read_file(path, &b, err, errlen) != 0)
        return -1;
    const int rc = tbl_parse(b.p, b.cap, path, meta, w, cap, err, errlen);
    free(b.p);
    return rc;
}

int tbl_open(const char *tables, const char *scn_path, scenario_t *scn, tbl_meta_t *meta,
             float *w, size_t cap, char *err, size_t errlen)
{
    scn_default(scn);
    if (scn_path && scn_load(scn, scn_path, err, errlen) != 0)
        return -1;
    if (tbl_load(tables, meta, w, cap, err, errlen) != 0)
        return -1;
    scn->model = (arm_model_t)meta->model;
    if (meta->scenario_hash != (uint32_t)scn_hash(scn)) {
        snprintf(err, errlen, "%s: trained for another scenario (pass its --scenario)", tables);
        return -1;
    }
    return 0;
}
