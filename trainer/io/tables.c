/* tables.c - the tables/checkpoint file (format in tables.h). */
#include "io/tables.h"

#include "rlarm_ctrl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/core_status.h"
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

static void put_chr(buf_t *b, char c)
{
    b->p[b->n++] = (unsigned char)c;
}

static char get_chr(buf_t *b)
{
    if (b->n + 1 > b->cap) {
        b->bad = 1;
        return 0;
    }
    return (char)b->p[b->n++];
}

/* The header's functions, one per field type, by the names TBL_HEADER_FIELDS uses. */
#define put_U32 put_u32
#define put_U64 put_u64
#define put_F32 put_f32
#define put_CHR put_chr
#define get_U32 get_u32
#define get_U64 get_u64
#define get_F32 get_f32
#define get_CHR get_chr

#define DESCRIBE(name, type, count, what) {#name, TBL_TYPE_NAME_##type, count, TBL_BYTES_##type, what},
#define TBL_TYPE_NAME_U32 "u32"
#define TBL_TYPE_NAME_U64 "u64"
#define TBL_TYPE_NAME_F32 "f32"
#define TBL_TYPE_NAME_CHR "chr"
const tbl_field_t tbl_fields[] = {TBL_HEADER_FIELDS(DESCRIBE)};
const unsigned tbl_n_fields = sizeof tbl_fields / sizeof tbl_fields[0];
const tbl_field_t tbl_run_fields[] = {TBL_RUN_FIELDS(DESCRIBE)};
const unsigned tbl_n_run_fields = sizeof tbl_run_fields / sizeof tbl_run_fields[0];

static size_t header_bytes(void)
{
    return TBL_HEADER_BYTES;
}

/* Bytes of the run record after the weights: a checkpoint's only. */
static size_t run_bytes(uint32_t kind)
{
    return kind == TBL_KIND_CHECKPOINT ? TBL_RUN_BYTES : 0;
}

/* The header fields of meta, as the file holds them. */
static void header_of(const tbl_meta_t *m, tbl_header_t *h)
{
    const cmac_layout_t *L = &m->layout;
    const learner_params_t *p = &m->params;
    memset(h, 0, sizeof *h);
    memcpy(h->magic, TBL_MAGIC, 8); /* with its NUL */
    h->version[0] = TBL_VERSION;
    h->kind[0] = m->kind;
    h->joints[0] = RLARM_JOINTS;
    h->k[0] = RLARM_CMAC_K;
    h->funcs[0] = RLARM_FUNCS;
    h->size[0] = L->size;
    h->hashed[0] = L->hashed;
    memcpy(h->lo, L->lo, sizeof h->lo);
    memcpy(h->width, L->width, sizeof h->width);
    memcpy(h->q, L->q, sizeof h->q);
    memcpy(h->preset, m->preset, strnlen(m->preset, 15));
    h->scenario_hash[0] = m->scenario_hash;
    h->model[0] = m->model;
    h->dt[0] = m->dt;
    h->torque_max[0] = m->torque_max;
    h->alpha[0] = p->alpha;
    h->beta[0] = p->beta;
    h->lambda[0] = p->lambda;
    h->gamma[0] = p->gamma;
    h->sigma_init[0] = p->sigma_init;
    h->sigma_min[0] = p->sigma_min;
    h->sigma_max[0] = p->sigma_max;
    h->mu_max[0] = p->mu_max;
    h->queue_len[0] = p->queue_len;
    h->seed[0] = m->seed;
    h->cycles[0] = m->cycles;
    h->prng_state[0] = m->prng.state;
    h->prng_inc[0] = m->prng.inc;
    h->prng_spare[0] = m->prng.spare;
    h->prng_has_spare[0] = m->prng.has_spare;
#if RLARM_GOAL_INPUTS > 0
    h->goal_enc[0] = m->goal.enc;
    memcpy(h->goal_link, m->goal.link, sizeof h->goal_link);
#endif
}

#define PUT(name, type, count, what)                                                       \
    for (int i = 0; i < (count); i++)                                                      \
        put_##type(b, h->name[i]);
#define GET(name, type, count, what)                                                       \
    for (int i = 0; i < (count); i++)                                                      \
        h->name[i] = get_##type(b);

static void put_header(buf_t *b, const tbl_meta_t *m)
{
    tbl_header_t hdr;
    const tbl_header_t *h = &hdr;
    header_of(m, &hdr);
    TBL_HEADER_FIELDS(PUT)
}

static void get_header(buf_t *b, tbl_header_t *h)
{
    TBL_HEADER_FIELDS(GET)
}

#define PUT_RUN(name, type, count, what) put_##type(b, r->name);
#define GET_RUN(name, type, count, what) r->name = get_##type(b);

static void put_run(buf_t *b, const tbl_run_t *r)
{
    TBL_RUN_FIELDS(PUT_RUN)
}

static void get_run(buf_t *b, tbl_run_t *r)
{
    TBL_RUN_FIELDS(GET_RUN)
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
    buf_t b = {NULL, 0, header_bytes() + 4 * nw + run_bytes(meta->kind) + 4, 0};
    b.p = malloc(b.cap);
    if (!b.p)
        return fail(err, errlen, TBL_E_NOMEM, path, "out of memory");
    put_header(&b, meta);
    for (size_t i = 0; i < nw; i++)
        put_f32(&b, w[i]);
    if (meta->kind == TBL_KIND_CHECKPOINT)
        put_run(&b, &meta->run);
    put_u32(&b, ctrl_crc32(0, b.p, b.n));

    /* Atomic replace: a crash leaves either the old file or the new one. */
    const int rc = fio_write_file(path, b.p, b.n, err, errlen);
    free(b.p);
    return rc != 0 ? TBL_E_IO : 0;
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
        return TBL_E_IO;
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
    tbl_header_t h;
    b->n = 0;
    get_header(b, &h);
    if (b->bad)
        return fail(err, errlen, TBL_E_FORMAT, path, "truncated header");
    if (h.version[0] != TBL_VERSION) {
        snprintf(msg, sizeof msg, "format version %u, this build reads version %u",
                 h.version[0], TBL_VERSION);
        return fail(err, errlen, TBL_E_FORMAT, path, msg);
    }
    if (h.joints[0] != RLARM_JOINTS || h.k[0] != RLARM_CMAC_K || h.funcs[0] != RLARM_FUNCS) {
        snprintf(msg, sizeof msg,
                 "made for %u joints, K = %u, %u functions; this build has %d, %d, %d",
                 h.joints[0], h.k[0], h.funcs[0], RLARM_JOINTS, RLARM_CMAC_K, RLARM_FUNCS);
        return fail(err, errlen, TBL_E_LAYOUT, path, msg);
    }
    m->kind = h.kind[0];
    if (m->kind != TBL_KIND_TABLES && m->kind != TBL_KIND_CHECKPOINT)
        return fail(err, errlen, TBL_E_FORMAT, path,
                    "unknown kind (allowed: 0 tables, 1 checkpoint)");
    const int lrc = cmac_layout_init(&m->layout, h.lo, h.width, h.q, h.size[0]);
    if (lrc != CMAC_OK) {
        snprintf(msg, sizeof msg, "invalid CMAC layout: %s", cmac_status_name(lrc));
        return fail(err, errlen, TBL_E_LAYOUT, path, msg);
    }
    if (m->layout.hashed != h.hashed[0])
        return fail(err, errlen, TBL_E_LAYOUT, path,
                    "invalid CMAC layout: the hashed flag disagrees with the size");
    memcpy(m->preset, h.preset, 16);
    m->preset[15] = '\0';
    m->scenario_hash = h.scenario_hash[0];
    m->model = h.model[0];
    m->dt = h.dt[0];
    m->torque_max = h.torque_max[0];
    learner_params_t *p = &m->params;
    p->alpha = h.alpha[0];
    p->beta = h.beta[0];
    p->lambda = h.lambda[0];
    p->gamma = h.gamma[0];
    p->sigma_init = h.sigma_init[0];
    p->sigma_min = h.sigma_min[0];
    p->sigma_max = h.sigma_max[0];
    p->mu_max = h.mu_max[0];
    p->queue_len = h.queue_len[0];
    m->seed = h.seed[0];
    m->cycles = h.cycles[0];
    m->prng.state = h.prng_state[0];
    m->prng.inc = h.prng_inc[0];
    m->prng.spare = h.prng_spare[0];
    m->prng.has_spare = h.prng_has_spare[0];
    memset(&m->goal, 0, sizeof m->goal);
#if RLARM_GOAL_INPUTS > 0
    m->goal.enc = h.goal_enc[0];
    memcpy(m->goal.link, h.goal_link, sizeof m->goal.link);
    if (goal_geom_check(&m->goal) != GOAL_OK)
        return fail(err, errlen, TBL_E_VALUE, path,
                    "invalid goal inputs (allowed: goal_enc 0 or 1, link lengths finite, > 0)");
#endif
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

/* Header bytes of the two-joint build with goal inputs (RLARM_GOAL_INPUTS = 2) and
 * without: the goal build's header has lo, width and q for two more inputs and
 * TBL_GOAL_FIELDS (goal_enc, goal_link[2]). */
#define TBL_GOAL_EXTRA (2 * (4 + 4 + 4) + 4 + 4 * 2)

/* 1 when b (its CRC checked) is a two-joint file of the other goal build: its joints
 * and size, which stand before the per-input fields in both, fit the other build's
 * header length and not this one's. The header would be misread from the first
 * per-input field on, so this is told before it is read. */
static int other_build(const buf_t *b)
{
    if (RLARM_JOINTS != 2 || b->cap < 36)
        return 0;
    buf_t r = *b;
    r.n = 16;
    const uint32_t joints = get_u32(&r);
    r.n = 28;
    const uint64_t cells = get_u32(&r);
    const size_t other = RLARM_GOAL_INPUTS > 0 ? TBL_HEADER_BYTES - TBL_GOAL_EXTRA
                                               : TBL_HEADER_BYTES + TBL_GOAL_EXTRA;
    const uint64_t wb = 4u * RLARM_FUNCS * cells;
    for (uint32_t kind = TBL_KIND_TABLES; kind <= TBL_KIND_CHECKPOINT; kind++) {
        const uint64_t tail = wb + run_bytes(kind) + 4u;
        if (joints == 2u && b->cap == other + tail && b->cap != header_bytes() + tail)
            return 1;
    }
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
    if (ctrl_crc32(0, b.p, b.cap - 4) !=
        ((uint32_t)b.p[b.cap - 4] | (uint32_t)b.p[b.cap - 3] << 8 |
         (uint32_t)b.p[b.cap - 2] << 16 | (uint32_t)b.p[b.cap - 1] << 24)) {
        if (memcmp(b.p, TBL_MAGIC, 8) != 0)
            return fail(err, errlen, TBL_E_FORMAT, name, "not an rlarm tables file (bad magic)");
        return fail(err, errlen, TBL_E_CRC, name, "CRC-32 mismatch: truncated or corrupted");
    }
    if (other_build(&b))
        return fail(err, errlen, TBL_E_LAYOUT, name,
                    RLARM_GOAL_INPUTS > 0 ? "a tables file without goal inputs (build/rlarm's); "
                                            "this build (build/rlarm-goal) needs goal tables"
                                          : "a tables file with goal inputs (build/rlarm-goal's); "
                                            "this build has none");
    const int hrc = parse_header(&b, &m, name, err, errlen);
    if (hrc != 0)
        return hrc;
    const size_t nw = (size_t)m.layout.size * RLARM_FUNCS;
    if (m.kind == TBL_KIND_CHECKPOINT && b.n + 4 * nw + 4 == b.cap)
        return fail(err, errlen, TBL_E_FORMAT, name, "a checkpoint without its run record "
                                                     "(written by an older rlarm): it cannot "
                                                     "be resumed safely");
    if (b.n + 4 * nw + run_bytes(m.kind) + 4 != b.cap)
        return fail(err, errlen, TBL_E_FORMAT, name, "weights do not match the layout's size");
    if (nw > cap)
        return fail(err, errlen, TBL_E_LAYOUT, name, "table larger than this build's capacity");
    /* Every weight finite and within the bounds the file records before any is
     * copied: a bad file never half-loads. Neither can come from a sane trainer
     * (the learner clips, tbl_save refuses non-finite weights). */
    for (size_t i = 0; i < nw; i++) {
        const float f = get_f32(&b);
        const char *why = weight_fault(&m.params, (int)(i % RLARM_FUNCS), f);
        if (why) {
            snprintf(msg, sizeof msg, "weight %zu (cell %zu, function %zu) %s", i,
                     i / RLARM_FUNCS, i % RLARM_FUNCS, why);
            return fail(err, errlen, TBL_E_VALUE, name, msg);
        }
    }
    memset(&m.run, 0, sizeof m.run);
    if (m.kind == TBL_KIND_CHECKPOINT) {
        get_run(&b, &m.run);
        if (m.run.trials < 1 || m.run.trials > TBL_MAX_TRIALS || m.run.log_bytes == 0)
            return fail(err, errlen, TBL_E_VALUE, name, "invalid run record (trials or log size)");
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
    if (scn_open(scn, scn_path, err, errlen) != 0)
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
