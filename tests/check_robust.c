/*
 * check_robust.c - bad input (issue 5): truncated, corrupted, wrong-version and
 * wrong-layout tables files and checkpoints; bad command-line values of train,
 * eval and simulate; bad scenario files. Every bad input must give -1 or exit 2,
 * one line naming the file or option, and write nothing.
 *
 * Each test prints how many bad inputs it tried ("robust: ..."): the README's
 * Reliability figures come from these lines.
 */
#include <check.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "app/cli.h"
#include "rlarm_ctrl.h"
#include "io/core_status.h"
#include "io/pil_link.h"
#include "io/scenario_file.h"
#include "io/tables.h"
#include "sim/scenario.h"
#include "learn/train.h"

#define CAP ((size_t)RLARM_CMAC_CAPACITY * RLARM_FUNCS)
#define HDR 188u            /* header bytes for J = 2 (tables.h) */
#define OFF_VERSION 8u      /* byte offsets of fields, tables.h */
#define OFF_KIND 12u
#define OFF_JOINTS 16u
#define OFF_K 20u
#define OFF_FUNCS 24u
#define OFF_SIZE 28u
#define OFF_HASHED 32u
#define OFF_LO 36u
#define OFF_WIDTH 52u
#define OFF_Q 68u

static char dir[64];
static float w[CAP], out_w[CAP];
static unsigned char good[1 << 20];  /* a small valid tables file (64 cells, hashed) */
static size_t good_n;
static unsigned char big[1 << 20];   /* a full-size one (case2, 20736 cells) */
static size_t big_n;
static unsigned char work[1 << 20];

static void robust_report(const char *fmt, ...)
{
    va_list ap;
    printf("robust: ");
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    putchar('\n');
    fflush(stdout);
}

static size_t slurp(const char *path, unsigned char *buf, size_t cap)
{
    FILE *f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    const size_t n = fread(buf, 1, cap, f);
    fclose(f);
    return n;
}

static void spit(const char *path, const void *buf, size_t n)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(buf, 1, n, f), n);
    ck_assert_int_eq(fclose(f), 0);
}

/* A tables file of preset case2 hashed into `size` cells, a few trained trials. */
static size_t make_tables(const char *path, uint32_t size, uint32_t kind, unsigned char *buf)
{
    static trainer_t t;
    scenario_t scn;
    preset_t p;
    train_stats_t st;
    scn_default(&scn);
    ck_assert_int_eq(preset_get("case2", &scn, size, &p), 0);
    trainer_init(&t, &scn, &p, w, 3, 1);
    memset(&st, 0, sizeof st);
    trainer_cycle(&t, 20, &st);
    tbl_meta_t m;
    memset(&m, 0, sizeof m);
    m.kind = kind;
    m.layout = p.layout;
    strcpy(m.preset, "case2");
    m.scenario_hash = (uint32_t)scn_hash(&scn);
    m.params = p.params;
    m.seed = 3;
    m.cycles = 1;
    m.prng = t.agent.prng;
    m.dt = 0.02f;
    m.torque_max = 20.0f;
    char err[256];
    ck_assert_int_eq(tbl_save(path, &m, w, err, sizeof err), 0);
    return slurp(path, buf, 1 << 20);
}

static void setup(void)
{
    snprintf(dir, sizeof dir, "/tmp/rlarm_robust_XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(dir));
    char path[128];
    snprintf(path, sizeof path, "%s/small.bin", dir);
    good_n = make_tables(path, 64, TBL_KIND_TABLES, good);
    ck_assert_uint_eq(good_n, HDR + 64u * RLARM_FUNCS * 4u + 4u);
}

static void teardown(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
}

static void put_u32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

static void fix_crc(unsigned char *p, size_t n)
{
    put_u32(p + n - 4, ctrl_crc32(0, p, n - 4));
}

/* tbl_parse must refuse p[0..n): -1, a one-line message, the outputs untouched. */
static void refused(const unsigned char *p, size_t n, const char *want)
{
    tbl_meta_t m, before;
    char err[512] = "";
    memset(&m, 0x5a, sizeof m);
    memcpy(&before, &m, sizeof before); /* padding included */
    out_w[0] = 777.0f;
    ck_assert_int_lt(tbl_parse(p, n, "f.bin", &m, out_w, CAP, err, sizeof err), 0);
    ck_assert_mem_eq(&m, &before, sizeof m);
    ck_assert(out_w[0] == 777.0f);
    ck_assert_msg(strncmp(err, "f.bin: ", 7) == 0 && strchr(err, '\n') == NULL, "%s", err);
    if (want)
        ck_assert_msg(strstr(err, want) != NULL, "want '%s' in '%s'", want, err);
}

static int accepted(const unsigned char *p, size_t n, tbl_meta_t *m)
{
    char err[512];
    return tbl_parse(p, n, "f.bin", m, out_w, CAP, err, sizeof err) == 0;
}

/* ---- tables files ---------------------------------------------------------------- */

START_TEST(truncated_every_length)
{
    tbl_meta_t m;
    ck_assert(accepted(good, good_n, &m));
    for (size_t n = 0; n < good_n; n++)
        refused(good, n, n < HDR + 4 ? (n < 8 ? NULL : "truncated") : "CRC");
    /* the full-size table: every length of the header, a sample in the weights */
    char path[128];
    snprintf(path, sizeof path, "%s/big.bin", dir);
    big_n = make_tables(path, 0, TBL_KIND_TABLES, big);
    ck_assert_uint_eq(big_n, HDR + 20736u * RLARM_FUNCS * 4u + 4u);
    unsigned sampled = 0;
    for (size_t n = 0; n < big_n; n += n < HDR + 8 ? 1 : 4099, sampled++)
        refused(big, n, NULL);
    /* through a file too (tbl_load), at a few lengths */
    unsigned via_file = 0;
    for (size_t n = 0; n < good_n; n += 97, via_file++) {
        snprintf(path, sizeof path, "%s/cut.bin", dir);
        spit(path, good, n);
        char err[512];
        ck_assert_int_lt(tbl_load(path, &m, out_w, CAP, err, sizeof err), 0);
    }
    robust_report("tables: %zu truncated lengths of a 64-cell file (every one), %u of a "
                  "20736-cell file (every header length, every 4099th after), %u via files: "
                  "all refused", good_n, sampled, via_file);
}
END_TEST

START_TEST(every_bit_flip)
{
    unsigned flips = 0;
    for (size_t byte = 0; byte < good_n; byte++)
        for (int bit = 0; bit < 8; bit++, flips++) {
            memcpy(work, good, good_n);
            work[byte] ^= (unsigned char)(1u << bit);
            refused(work, good_n, byte < 8 ? NULL : "CRC");
        }
    /* The same flips in the header with the CRC made right again: the field checks
     * behind the CRC. Structural fields (magic, version, joints, K, functions, size,
     * hashed) are refused but for a kind 0 <-> 1 flip; anything accepted is sane. */
    unsigned fixed = 0, refused_n = 0;
    for (size_t byte = 0; byte < HDR; byte++)
        for (int bit = 0; bit < 8; bit++, fixed++) {
            memcpy(work, good, good_n);
            work[byte] ^= (unsigned char)(1u << bit);
            fix_crc(work, good_n);
            tbl_meta_t m;
            const int structural = byte < OFF_LO && !(byte == OFF_KIND && bit == 0);
            if (structural) {
                refused(work, good_n, NULL);
                refused_n++;
            } else if (!accepted(work, good_n, &m)) {
                refused_n++;
            } else {
                ck_assert(m.kind <= 1u && m.model <= 1u && isfinite(m.dt) && m.dt > 0.0f);
                ck_assert(isfinite(m.layout.lo[0]) && m.layout.width[0] > 0.0f);
            }
        }
    robust_report("tables: %u single-bit flips (every bit of a 64-cell file) refused by the "
                  "CRC; %u header flips with the CRC fixed: %u refused by the field checks, "
                  "the rest loaded sane", flips, fixed, refused_n);
}
END_TEST

START_TEST(wrong_version_and_layout)
{
    static const struct {
        uint32_t off, value;
        const char *want;
    } bad[] = {
        {OFF_VERSION, 0, "format version"},  {OFF_VERSION, 2, "format version"},
        {OFF_VERSION, 0xffffffffu, "format version"},
        {OFF_KIND, 2, "kind"},               {OFF_KIND, 0xffffffffu, "kind"},
        {OFF_JOINTS, 1, "joints"},           {OFF_JOINTS, 3, "joints"},
        {OFF_JOINTS, 0, "joints"},           {OFF_K, 1, "K ="},
        {OFF_K, RLARM_CMAC_K + 1, "K ="},    {OFF_K, 0, "K ="},
        {OFF_FUNCS, 3, "functions"},         {OFF_FUNCS, 6, "functions"},
        {OFF_SIZE, 0, "layout"},             {OFF_SIZE, 63, "layout"},
        {OFF_SIZE, 128, "size"},             {OFF_SIZE, 32, "size"},
        {OFF_SIZE, RLARM_CMAC_CAPACITY * 2, "layout"},
        {OFF_HASHED, 0, "layout"},           {OFF_HASHED, 2, "layout"},
        {OFF_Q, 0, "layout"},                {OFF_Q, 70000, "layout"},
        {OFF_WIDTH, 0x7fc00000u, "layout"},  /* NaN */
        {OFF_WIDTH, 0x7f800000u, "layout"},  /* +inf */
        {OFF_WIDTH, 0, "layout"},            {OFF_WIDTH, 0xbf800000u, "layout"}, /* -1 */
        {OFF_WIDTH, 1, "layout"},            /* the smallest subnormal: K/width overflows */
        {OFF_LO, 0x7fc00000u, "layout"},     {OFF_LO, 0xff800000u, "layout"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        memcpy(work, good, good_n);
        put_u32(work + bad[k].off, bad[k].value);
        fix_crc(work, good_n);
        refused(work, good_n, bad[k].want);
    }
    /* a longer or shorter weight block than the layout says, CRC right */
    memcpy(work, good, good_n - 4);
    memset(work + good_n - 4, 0, 8);
    fix_crc(work, good_n + 4);
    refused(work, good_n + 4, "size");
    memcpy(work, good, good_n);
    memcpy(work + good_n - 8, work + good_n - 4, 4);
    fix_crc(work, good_n - 4);
    refused(work, good_n - 4, "size");
    /* room for fewer weights than the file has */
    tbl_meta_t m;
    char err[256];
    ck_assert_int_eq(tbl_parse(good, good_n, "f.bin", &m, out_w, 64u * RLARM_FUNCS - 1, err,
                               sizeof err), TBL_E_LAYOUT);
    ck_assert_ptr_nonnull(strstr(err, "capacity"));
    robust_report("tables: %zu wrong versions, kinds and layouts (joints, K, functions, size, "
                  "hashed, q, width, lo), 3 wrong weight counts: all refused, each by name",
                  sizeof bad / sizeof bad[0]);
}
END_TEST

/* Non-finite numbers behind a good CRC: weights, learning constants, dt, torque. */
START_TEST(non_finite_values)
{
    static const uint32_t nonfinite[] = {0x7fc00000u, 0xffc00001u, 0x7f800000u, 0xff800000u,
                                         0x7f800001u};
    const size_t nw = 64u * RLARM_FUNCS;
    const size_t where[] = {0, 1, nw / 2, nw - 1};
    unsigned tried = 0;
    for (size_t a = 0; a < sizeof where / sizeof where[0]; a++)
        for (size_t b = 0; b < sizeof nonfinite / sizeof nonfinite[0]; b++, tried++) {
            memcpy(work, good, good_n);
            put_u32(work + HDR + 4 * where[a], nonfinite[b]);
            fix_crc(work, good_n);
            refused(work, good_n, "not finite");
        }
    /* dt at 108, torque_max at 112, alpha at 116, sigma_init at 132, PRNG spare at 180 */
    static const uint32_t fields[] = {108, 112, 116, 132, 180};
    for (size_t a = 0; a < sizeof fields / sizeof fields[0]; a++)
        for (size_t b = 0; b < 4; b++, tried++) {
            memcpy(work, good, good_n);
            put_u32(work + fields[a], nonfinite[b]);
            fix_crc(work, good_n);
            refused(work, good_n, a < 2 ? "dt or torque_max" : NULL);
        }
    /* tbl_save refuses them too, and the previous file stays as it was */
    char path[128], err[256];
    snprintf(path, sizeof path, "%s/small.bin", dir);
    tbl_meta_t m;
    ck_assert_int_eq(tbl_load(path, &m, out_w, CAP, err, sizeof err), 0);
    out_w[17] = NAN;
    ck_assert_int_eq(tbl_save(path, &m, out_w, err, sizeof err), TBL_E_VALUE);
    ck_assert_ptr_nonnull(strstr(err, "not finite"));
    ck_assert_uint_eq(slurp(path, work, sizeof work), good_n);
    ck_assert_mem_eq(work, good, good_n);
    robust_report("tables: %u non-finite weights and header numbers behind a good CRC: all "
                  "refused; saving a NaN weight refused, old file intact", tried);
}
END_TEST

/* Weights beyond the bounds the file records (mu_max, the sigma band; the learner
 * clips to them, so no trainer writes such a file) are refused, naming the weight;
 * a weight exactly at a bound loads. */
START_TEST(weights_beyond_bounds)
{
    const float k = (float)RLARM_CMAC_K, mu_max = 20.0f, s_min = 0.5f, s_max = 10.0f;
    const struct {
        int f;        /* function */
        float v;      /* weight */
        const char *why; /* NULL: loads */
    } cases[] = {
        {RLARM_F_MU(0), mu_max / k, NULL},
        {RLARM_F_MU(1), -mu_max / k, NULL},
        {RLARM_F_MU(0), nextafterf(mu_max / k, 1e9f), "torque bound"},
        {RLARM_F_MU(1), -2.0f * mu_max / k, "torque bound"},
        {RLARM_F_SIGMA(0), s_min / k, NULL},
        {RLARM_F_SIGMA(1), s_max / k, NULL},
        {RLARM_F_SIGMA(0), nextafterf(s_min / k, 0.0f), "sigma band"},
        {RLARM_F_SIGMA(1), nextafterf(s_max / k, 1e9f), "sigma band"},
        {RLARM_F_SIGMA(0), 0.0f, "sigma band"},
        {RLARM_F_SIGMA(0), -1.0f, "sigma band"},
        {RLARM_F_V, 1e30f, NULL}, /* V has no bound */
    };
    const int n = (int)(sizeof cases / sizeof cases[0]);
    char path[128], err[256];
    tbl_meta_t m;
    snprintf(path, sizeof path, "%s/bounds.bin", dir);
    for (int i = 0; i < n; i++) {
        memcpy(work, good, good_n);
        const size_t cell = 37, off = HDR + 4 * (cell * RLARM_FUNCS + (size_t)cases[i].f);
        uint32_t u;
        memcpy(&u, &cases[i].v, 4);
        put_u32(work + off, u);
        fix_crc(work, good_n);
        spit(path, work, good_n);
        const int rc = tbl_load(path, &m, out_w, CAP, err, sizeof err);
        if (cases[i].why == NULL) {
            ck_assert_msg(rc == 0, "case %d refused: %s", i, err);
        } else {
            ck_assert_msg(rc == TBL_E_VALUE, "case %d loaded (%d)", i, rc);
            ck_assert_msg(strstr(err, cases[i].why) && strstr(err, "cell 37"),
                          "case %d: '%s'", i, err);
        }
    }
    robust_report("tables: %d weights at and beyond the file's mu and sigma bounds: beyond "
                  "refused naming the weight, at the bound loaded", n);
}
END_TEST

/* A two-joint file holds one value of each per-joint learning constant for both
 * joints (tables.h): constants that differ between the joints are refused, for
 * each of the five, and the previous file stays as it was. */
START_TEST(two_joint_constants_differ)
{
    char path[128], err[256];
    tbl_meta_t m;
    snprintf(path, sizeof path, "%s/small.bin", dir);
    spit(path, good, good_n);
    ck_assert_int_eq(tbl_load(path, &m, out_w, CAP, err, sizeof err), 0);
    for (int c = 0; c < 5; c++) {
        tbl_meta_t b = m;
        learner_params_t *p = &b.params;
        float *v = c == 0 ? p->beta : c == 1 ? p->sigma_init : c == 2 ? p->sigma_min
                 : c == 3 ? p->sigma_max : p->mu_max;
        v[1] = nextafterf(v[0], 0.0f);
        ck_assert_int_eq(tbl_save(path, &b, out_w, err, sizeof err), TBL_E_VALUE);
        ck_assert_ptr_nonnull(strstr(err, "differ"));
    }
    ck_assert_uint_eq(slurp(path, work, sizeof work), good_n);
    ck_assert_mem_eq(work, good, good_n);
    ck_assert_int_eq(tbl_save(path, &m, out_w, err, sizeof err), 0); /* equal: written */
    ck_assert_uint_eq(slurp(path, work, sizeof work), good_n);
    ck_assert_mem_eq(work, good, good_n);
}
END_TEST

START_TEST(not_a_tables_file)
{
    char path[128], err[512];
    tbl_meta_t m;
    static const char *texts[] = {"", "x", "dt = 0.02\n", "RLARMTB", "RLARMTC\0garbage"};
    for (size_t k = 0; k < sizeof texts / sizeof texts[0]; k++)
        refused((const unsigned char *)texts[k], strlen(texts[k]) + (k == 4 ? 9 : 0), NULL);
    /* a missing file, a folder, a file larger than any table */
    snprintf(path, sizeof path, "%s/missing.bin", dir);
    ck_assert_int_eq(tbl_load(path, &m, out_w, CAP, err, sizeof err), TBL_E_IO);
    ck_assert_ptr_nonnull(strstr(err, "cannot open"));
    ck_assert_int_eq(tbl_load(dir, &m, out_w, CAP, err, sizeof err), TBL_E_IO);
    snprintf(path, sizeof path, "%s/huge.bin", dir);
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fseek(f, 4L << 20, SEEK_SET), 0);
    fputc(0, f);
    fclose(f);
    ck_assert_int_eq(tbl_load(path, &m, out_w, CAP, err, sizeof err), TBL_E_LAYOUT);
    ck_assert_ptr_nonnull(strstr(err, "too large"));
    robust_report("tables: 8 non-tables inputs (text, wrong magic, missing, a folder, 4 MB): "
                  "all refused");
}
END_TEST

/* ---- the command line ------------------------------------------------------------ */

/* Runs cmd(argv) with stderr captured into msg (NUL-terminated). Returns its code. */
static int run_cmd(int (*cmd)(int, char **), const char *const *args, char *msg, size_t cap)
{
    static char buf[24][1100];
    char *argv[25];
    int argc = 0;
    for (; args[argc] && argc < 24; argc++) {
        snprintf(buf[argc], sizeof buf[argc], "%s", args[argc]);
        argv[argc] = buf[argc];
    }
    argv[argc] = NULL;
    fflush(stderr);
    fflush(stdout);
    const int saved = dup(2), saved_out = dup(1);
    FILE *tmp = tmpfile(), *null = fopen("/dev/null", "w");
    ck_assert_ptr_nonnull(tmp);
    ck_assert_ptr_nonnull(null);
    dup2(fileno(tmp), 2);
    dup2(fileno(null), 1); /* a command that wrongly succeeds may print a lot */
    const int rc = cmd(argc, argv);
    fflush(stderr);
    fflush(stdout);
    dup2(saved, 2);
    dup2(saved_out, 1);
    close(saved);
    close(saved_out);
    fclose(null);
    rewind(tmp);
    const size_t n = fread(msg, 1, cap - 1, tmp);
    msg[n] = '\0';
    fclose(tmp);
    return rc;
}

/* Exit 2 and exactly one line on stderr that contains `name`. */
static void bad_args(int (*cmd)(int, char **), const char *const *args, const char *name)
{
    char msg[2048];
    const int rc = run_cmd(cmd, args, msg, sizeof msg);
    char all[512] = "";
    for (int i = 0; args[i]; i++)
        snprintf(all + strlen(all), sizeof all - strlen(all), " %.40s", args[i]);
    ck_assert_msg(rc == EXIT_BADARG, "%s: exit %d, want 2 (%s)", all, rc, msg);
    const char *nl = strchr(msg, '\n');
    ck_assert_msg(nl != NULL && nl[1] == '\0', "%s: want one line, got '%s'", all, msg);
    ck_assert_msg(strncmp(msg, "rlarm ", 6) == 0 && strstr(msg, name) != NULL,
                  "%s: want '%s' named in '%s'", all, name, msg);
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* Bad values of an option in [lo, hi]: just outside each end, then the common ones. */
static int bad_values(const char *lo_minus, const char *hi_plus, const char *const *common,
                      size_t n_common, const char **out)
{
    int n = 0;
    out[n++] = lo_minus;
    out[n++] = hi_plus;
    for (size_t k = 0; k < n_common; k++)
        out[n++] = common[k];
    return n;
}

/* Bad values of an integer option in [lo, hi]. */
static int bad_longs(const char *lo_minus, const char *hi_plus, const char **out)
{
    static const char *const common[] = {"", "abc", "1x", "0x10", "1.5", "nan", "inf", "1e3",
                                         "99999999999999999999", "-99999999999999999999", " ",
                                         "--"};
    return bad_values(lo_minus, hi_plus, common, sizeof common / sizeof common[0], out);
}

/* Bad values of a real option. */
static int bad_doubles(const char *lo_minus, const char *hi_plus, const char **out)
{
    static const char *const common[] = {"", "abc", "1x", "nan", "-nan", "inf", "-inf",
                                         "1e999", "-1e999", "1,2", " ", "0x1p-1074"};
    return bad_values(lo_minus, hi_plus, common, sizeof common / sizeof common[0], out);
}

START_TEST(train_bad_options)
{
    char run[128], msg[2048];
    snprintf(run, sizeof run, "%s/run", dir);
    static const struct {
        const char *opt, *lo, *hi;
        int real;
    } num[] = {
        {"--seed", "-1", "2147483648", 0},       {"--cycles", "0", "100001", 0},
        {"--trials", "0", "1000001", 0},         {"--checkpoint-every", "0", "100001", 0},
        {"--size", "63", "65536", 0},            {"--sigma-min", "0.0099", "100.01", 1},
        {"--sigma-max", "0.0099", "100.01", 1},
    };
    int tried = 0;
    for (size_t k = 0; k < sizeof num / sizeof num[0]; k++) {
        const char *vals[32];
        const int n = num[k].real ? bad_doubles(num[k].lo, num[k].hi, vals)
                                  : bad_longs(num[k].lo, num[k].hi, vals);
        for (int v = 0; v < n; v++, tried++) {
            const char *a[] = {"train", "--out", run, num[k].opt, vals[v], NULL};
            bad_args(cmd_train, a, num[k].opt);
        }
        const char *miss[] = {"train", "--out", run, num[k].opt, NULL};
        bad_args(cmd_train, miss, num[k].opt);
        tried++;
    }
    static const char *const other[][4] = {
        {"--preset", "case3", NULL}, {"--preset", "", NULL},      {"--preset", "CASE1", NULL},
        {"--model", "stiff", NULL},  {"--model", "", NULL},       {"--size", "5000", NULL},
        {"--size", "100", NULL},     {"--sigma-min", "50", NULL}, {"--sigma-max", "5", NULL},
        {"--preset", NULL},          {"--model", NULL},           {"--scenario", NULL},
        {"--out", NULL},             {"--bogus", NULL},           {"-x", NULL},
        {"positional", NULL},
    };
    static const char *const name[] = {"--preset", "--preset", "--preset", "--model", "--model",
                                       "--size",   "--size",   "--sigma",  "--sigma", "--preset",
                                       "--model",  "--scenario", "--out",  "--bogus", "-x",
                                       "positional"};
    for (size_t k = 0; k < sizeof other / sizeof other[0]; k++, tried++) {
        const char *a[] = {"train", "--out", run, other[k][0], other[k][1], NULL};
        bad_args(cmd_train, a, name[k]);
    }
    static char longdir[1100];
    memset(longdir, 'd', 1001);
    longdir[1001] = '\0';
    const char *a1[] = {"train", "--out", "", NULL};
    const char *a2[] = {"train", "--out", longdir, NULL};
    bad_args(cmd_train, a1, "--out");
    bad_args(cmd_train, a2, "--out");
    tried += 2;
    /* --resume: no checkpoint; a tables file given as the checkpoint; enough cycles */
    const char *r1[] = {"train", "--resume", "--out", run, NULL};
    bad_args(cmd_train, r1, "checkpoint.bin");
    tried++;
    ck_assert(!exists(run));
    const char *ok[] = {"train", "--out", run, "--cycles", "2", "--trials", "50",
                        "--size", "64", "--model", "rigid", NULL};
    ck_assert_int_eq(run_cmd(cmd_train, ok, msg, sizeof msg), 0);
    char ck[200], tb[200], log[200], cmd[1024];
    snprintf(ck, sizeof ck, "%s/checkpoint.bin", run);
    snprintf(tb, sizeof tb, "%s/tables.bin", run);
    snprintf(log, sizeof log, "%s/log.csv", run);
    const char *r2[] = {"train", "--resume", "--cycles", "1", "--out", run, NULL};
    bad_args(cmd_train, r2, "--cycles");
    /* killed after the last checkpoint, before tables.bin: resume writes the same file */
    static unsigned char tb_a[1 << 16], tb_b[1 << 16];
    const size_t ntb = slurp(tb, tb_a, sizeof tb_a);
    ck_assert_int_eq(unlink(tb), 0);
    const char *r6[] = {"train", "--resume", "--cycles", "2", "--out", run, NULL};
    ck_assert_msg(run_cmd(cmd_train, r6, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_uint_eq(slurp(tb, tb_b, sizeof tb_b), ntb);
    ck_assert_mem_eq(tb_a, tb_b, ntb);
    const char *r3[] = {"train", "--resume", "--cycles", "3", "--model", "paper", "--out", run,
                        NULL};
    bad_args(cmd_train, r3, "--model");
    const char *r0[] = {"train", "--out", run, NULL};
    bad_args(cmd_train, r0, "--force");
    tried += 3;
    const size_t nlog = slurp(log, work, sizeof work);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s.keep' && cp '%s' '%s'", ck, ck, tb, ck);
    ck_assert_int_eq(system(cmd), 0);
    const char *r4[] = {"train", "--resume", "--cycles", "3", "--out", run, NULL};
    bad_args(cmd_train, r4, "not a checkpoint");
    tried++;
    ck_assert_uint_eq(slurp(log, work + nlog, sizeof work - nlog), nlog);
    ck_assert_mem_eq(work, work + nlog, nlog); /* the refused resumes left the log alone */
    /* the model comes from the checkpoint: a rigid run resumes without --model */
    snprintf(cmd, sizeof cmd, "mv '%s.keep' '%s'", ck, ck);
    ck_assert_int_eq(system(cmd), 0);
    const char *r5[] = {"train", "--resume", "--cycles", "3", "--trials", "50", "--out", run,
                        NULL};
    ck_assert_msg(run_cmd(cmd_train, r5, msg, sizeof msg) == 0, "%s", msg);
    robust_report("cli: %d bad train arguments (every option: out of range, not a number, "
                  "NaN, inf, overflow, missing value; unknown options; bad resumes): exit 2, "
                  "one line naming the option", tried);
}
END_TEST

START_TEST(eval_bad_options)
{
    char run[128], tb[200], ck[200], msg[2048], bogus[200];
    snprintf(run, sizeof run, "%s/run", dir);
    snprintf(tb, sizeof tb, "%s/tables.bin", run);
    snprintf(ck, sizeof ck, "%s/checkpoint.bin", run);
    snprintf(bogus, sizeof bogus, "%s/small.bin.txt", dir);
    const char *ok[] = {"train", "--out", run, "--cycles", "1", "--trials", "20", "--size", "64",
                        NULL};
    ck_assert_int_eq(run_cmd(cmd_train, ok, msg, sizeof msg), 0);
    int tried = 0;
    static const struct {
        const char *opt, *lo, *hi;
    } num[] = {{"--random", "-1", "3597"}, {"--seed", "-1", "2147483648"}};
    for (size_t k = 0; k < sizeof num / sizeof num[0]; k++) {
        const char *vals[32];
        const int n = bad_longs(num[k].lo, num[k].hi, vals);
        for (int v = 0; v < n; v++, tried++) {
            const char *a[] = {"eval", "--tables", tb, num[k].opt, vals[v], NULL};
            bad_args(cmd_eval, a, num[k].opt);
        }
    }
    spit(bogus, "tol = 0.02\n", 11);
    const char *bad[][8] = {
        {"eval", "--tables", NULL},
        {"eval", "--tables", bogus, NULL},
        {"eval", "--tables", run, NULL},
        {"eval", "--tables", "/nonexistent/tables.bin", NULL},
        {"eval", "--tables", tb, "--out", "", NULL},
        {"eval", "--tables", tb, "--scenario", "/nonexistent.scn", NULL},
        {"eval", "--tables", tb, "--scenario", bogus, NULL},
        {"eval", "--tables", tb, "--trace", "motion9", NULL},
        {"eval", "--tables", tb, "--trace", "motion1", NULL},
        {"eval", "--tables", tb, "--out", run, "--trace", "", NULL},
        {"eval", "--tables", tb, "--bogus", NULL},
        {"eval", "--tables", tb, "--random", NULL},
    };
    const char *const name[] = {"--tables", "bad magic", run, "/nonexistent/", "--out",
                                       "/nonexistent.scn", "another scenario", "--trace",
                                       "--trace", "--trace", "--bogus", "--random"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++, tried++)
        bad_args(cmd_eval, bad[k], name[k]);
    /* a checkpoint evaluates as well as tables (the same weights, mid-training) */
    const char *good_ck[] = {"eval", "--tables", ck, NULL};
    ck_assert_int_eq(run_cmd(cmd_eval, good_ck, msg, sizeof msg), 0);
    robust_report("cli: %d bad eval arguments (every option; wrong files): exit 2, one line "
                  "naming the option or file", tried);
}
END_TEST

START_TEST(simulate_bad_options)
{
    char tq[128];
    snprintf(tq, sizeof tq, "%s/tau.csv", dir);
    spit(tq, "1,2\n1,x\n", 8);
    int tried = 0;
    static const struct {
        const char *opt, *lo, *hi;
        int real;
    } num[] = {{"--steps", "-1", "1000001", 0},
               {"--dt", "9e-7", "10.001", 1},
               {"--substep", "9e-8", "10.001", 1}};
    for (size_t k = 0; k < sizeof num / sizeof num[0]; k++) {
        const char *vals[32];
        const int n = num[k].real ? bad_doubles(num[k].lo, num[k].hi, vals)
                                  : bad_longs(num[k].lo, num[k].hi, vals);
        for (int v = 0; v < n; v++, tried++) {
            const char *a[] = {"simulate", "--state", "3,0,0,0", "--torque", "0,0", "--steps",
                               "5", num[k].opt, vals[v], NULL};
            bad_args(cmd_simulate, a, num[k].opt);
        }
    }
    static const char *const vec[] = {"", "1,2,3", "1,2,3,4,5", "nan,0,0,0", "0,inf,0,0",
                                      "1e999,0,0,0", "1001,0,0,0", "0,10001,0,0", "0,0,-1001,0",
                                      "1;2;3;4", "1,2,3,", ",1,2,3"};
    for (size_t k = 0; k < sizeof vec / sizeof vec[0]; k++, tried++) {
        const char *a[] = {"simulate", "--state", vec[k], "--torque", "0,0", "--steps",
                           "5", NULL};
        bad_args(cmd_simulate, a, "--state");
    }
    static const char *const tau[] = {"", "1", "1,2,3", "nan,0", "0,-inf", "10001,0", "1 2",
                                      "1,2,"};
    for (size_t k = 0; k < sizeof tau / sizeof tau[0]; k++, tried++) {
        const char *a[] = {"simulate", "--state", "3,0,0,0", "--torque", tau[k],
                           "--steps", "5", NULL};
        bad_args(cmd_simulate, a, "--torque");
    }
    const char *bad[][10] = {
        {"simulate", "--state", "3,0,0,0", "--torques", tq, "--steps", "5", NULL},
        {"simulate", "--state", "3,0,0,0", "--torques", "/nonexistent", "--steps", "1", NULL},
        {"simulate", "--state", "3,0,0,0", "--torques", tq, "--steps", "2", NULL},
        {"simulate", "--state", "3,0,0,0", "--torque", "0,0", "--torques", tq, "--steps", "1"},
        {"simulate", "--state", "3,0,0,0", "--steps", "1", NULL},
        {"simulate", "--torque", "0,0", "--steps", "1", NULL},
        {"simulate", "--state", "3,0,0,0", "--torque", "0,0", NULL},
        {"simulate", "--state", "3,0,0,0", "--torque", "0,0", "--steps", "1", "--dt", "0.015"},
        {"simulate", "--state", "3,0,0,0", "--torque", "0,0", "--steps", "1", "--substep", "0.3"},
        {"simulate", "--model", "stiff", NULL},
        {"simulate", "--model", NULL},
        {"simulate", "--bogus", "1", NULL},
        {"simulate", "positional", NULL},
    };
    static const char *const name[] = {"--torques", "--torques", "--torques", "--torque",
                                       "--torque",  "--state",   "--steps",   "--substep",
                                       "--substep", "--model",   "--model",   "--bogus",
                                       "positional"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++, tried++)
        bad_args(cmd_simulate, bad[k], name[k]);
    robust_report("cli: %d bad simulate arguments (every option): exit 2, one line naming "
                  "the option", tried);
}
END_TEST

/* ---- scenario files through train: exit 2, file:line: field, nothing written ---------- */

START_TEST(bad_scenario_writes_nothing)
{
    static const struct {
        const char *text, *field;
    } bad[] = {
        {"model = stiff\n", "model"},           {"model =\n", "model"},
        {"dt = 0\n", "dt"},                     {"dt = -0.02\n", "dt"},
        {"dt = nan\n", "dt"},                   {"dt = inf\n", "dt"},
        {"dt = 1e999\n", "dt"},                 {"dt = 0.02x\n", "dt"},
        {"dt = 0.02, 0.03\n", "dt"},            {"dt = 2\n", "dt"},
        {"dt = 0.02\ndt = 0.02\n", "dt"},       {"substep = 0.03\n", "substep"},
        {"substep = 0.015\n", "substep"},       {"dt = 1\nsubstep = 0.00001\n", "substep"},
        {"substep = 0\n", "substep"},           {"torque_max = 0\n", "torque_max"},
        {"torque_max = -20\n", "torque_max"},   {"torque_max = 1e300\n", "torque_max"},
        {"max_steps = 0\n", "max_steps"},       {"max_steps = 1.5\n", "max_steps"},
        {"max_steps = 99999999999\n", "max_steps"},
        {"theta1_min = -1\n", "theta1_min"},    {"theta1_max = 7\n", "theta1_max"},
        {"theta1_min = 3\ntheta1_max = 2\n", "theta1_max"},
        {"theta2_min = 1\ntheta2_max = 1\n", "theta2_max"},
        {"theta2_min = -4\n", "theta2_min"},    {"dest = 5, 5\n", "dest"},
        {"dest = 0.0, 0.0\n", "dest"},          {"dest = 0.1\n", "dest"},
        {"dest = 0.1, nan\n", "dest"},          {"dest = 0.1, 0.1, 0.1\n", "dest"},
        {"dest = 0.35, 0.35\n", "dest"},        /* out of reach */
        {"dest = 0.18, 0.39\n", "dest"},        /* inside obstacle B */
        {"tol = 0\n", "tol"},                   {"tol = 1\n", "tol"},
        {"check_step = 0\n", "check_step"},     {"check_step = 1\n", "check_step"},
        {"obstacle = 1, 1, 2, 2\n", "obstacle"},  /* outside the workspace */
        {"obstacle = 0.2, 0.2, 0.1, 0.3\n", "obstacle"},
        {"obstacle = 0.2, 0.2, 0.3, 0.2\n", "obstacle"},
        {"obstacle = 0.2, 0.2, 0.3\n", "obstacle"},
        {"obstacle = 0.2, 0.2, 0.3, nan\n", "obstacle"},
        {"obstacle = -3, 0, 0, 1\n", "obstacle"},
        {"obstacle = 0,0,0.1,0.1\nobstacle = 0,0,0.1,0.1\nobstacle = 0,0,0.1,0.1\n"
         "obstacle = 0,0,0.1,0.1\nobstacle = 0,0,0.1,0.1\nobstacle = 0,0,0.1,0.1\n"
         "obstacle = 0,0,0.1,0.1\nobstacle = 0,0,0.1,0.1\nobstacle = 0,0,0.1,0.1\n", "obstacle"},
        {"obstacle = -0.3, 0.3, -0.1, 0.5\n", "dest"}, /* covers D */
        {"theta1_min = 3.16\ntheta1_max = 3.17\ntheta2_min = -0.83\ntheta2_max = -0.82\n"
         "tol = 0.2\n", "free starts"},          /* every start at D: training would hang */
        {"colour = red\n", "colour"},           {"dt 0.02\n", "line"},
        {"= 0.02\n", ""},                       {"dt = \n", "dt"},
    };
    char run[128], scn[128], log[160], msg[2048];
    snprintf(run, sizeof run, "%s/run", dir);
    snprintf(scn, sizeof scn, "%s/bad.scn", dir);
    snprintf(log, sizeof log, "%s/log.csv", run);
    int tried = 0;
    for (int pass = 0; pass < 2; pass++) {
        /* pass 0: no run folder, it must not appear; pass 1: an existing run and
         * --force, it must stay byte for byte */
        size_t nlog = 0;
        if (pass == 1) {
            const char *ok[] = {"train", "--out", run, "--cycles", "1", "--trials", "20",
                                "--size", "64", NULL};
            ck_assert_int_eq(run_cmd(cmd_train, ok, msg, sizeof msg), 0);
            nlog = slurp(log, work, sizeof work);
        }
        for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++, tried++) {
            spit(scn, bad[k].text, strlen(bad[k].text));
            const char *a[] = {"train", "--out", run, "--scenario", scn, "--force", NULL};
            bad_args(cmd_train, a, scn);
            run_cmd(cmd_train, a, msg, sizeof msg);
            ck_assert_msg(strstr(msg, bad[k].field) != NULL, "'%s': want field '%s' in '%s'",
                          bad[k].text, bad[k].field, msg);
            const char *at = strstr(msg, ".scn:");
            size_t digits = at ? strspn(at + 5, "0123456789") : 0;
            /* the free-start check is over the whole file: it names the file and fields */
            ck_assert_msg((digits > 0 && at[5 + digits] == ':') || strstr(msg, "free starts"),
                          "'%s': no file:line in '%s'",
                          bad[k].text, msg);
            if (pass == 0) {
                ck_assert_msg(!exists(run), "'%s' created the run folder", bad[k].text);
            } else {
                ck_assert_uint_eq(slurp(log, work + nlog, sizeof work - nlog), nlog);
                ck_assert_mem_eq(work, work + nlog, nlog);
            }
        }
    }
    robust_report("scenario: %zu bad scenario files (every key: type, range, NaN, inf, "
                  "duplicates, consistency: substep vs dt, joint limits, obstacles outside the "
                  "workspace or over D, D unreachable), each twice (no run / an existing run "
                  "with --force; %d runs): exit 2, file:line: field, nothing created or "
                  "changed", sizeof bad / sizeof bad[0], tried);
}
END_TEST

/* ---- the option tables and their one parser (app/cli.h) -------------------------- */

/* A table with every kind, for the parser alone. */
typedef struct {
    int flag, choice;
    long n;
    uint32_t u;
    double x, v[2];
    const char *name, *dep;
} parse_opts_t;

static const char *const parse_choices[] = {"red", "green", NULL};
#define PO(f) offsetof(parse_opts_t, f)
static const cli_opt_t parse_table[] = {
    {"--flag", CLI_FLAG, NULL, PO(flag), 0, 0, 0, NULL, NULL, 0, "a flag"},
    {"--n", CLI_INT, "N", PO(n), -5, 5, 0, NULL, NULL, 1, "an int"},
    {"--u", CLI_UINT, "N", PO(u), 1, 4000000000.0, 0, NULL, NULL, 0, "a uint"},
    {"--x", CLI_DOUBLE, "X", PO(x), 0.5, 1.5, 0, NULL, NULL, 0, "a real"},
    {"--v", CLI_DOUBLES, "A,B", PO(v), -1, 1, 2, NULL, NULL, 0, "two reals"},
    {"--name", CLI_STRING, "S", PO(name), 0, 4, 0, NULL, NULL, 0, "a name"},
    {"--choice", CLI_ENUM, NULL, PO(choice), 0, 0, 0, parse_choices, NULL, 0, "an enum"},
    {"--dep", CLI_STRING, "S", PO(dep), 0, 10, 0, NULL, "--name", 0, "needs --name"},
};
#undef PO
static const cli_cmd_t parse_cmd = {"ptest", "a test table", "About.", parse_table,
                                    sizeof parse_table / sizeof parse_table[0], NULL};

/* cli_parse of args (NULL-terminated, argv[0] included) through run_cmd: its stderr
 * into msg. */
static parse_opts_t *parse_out;
static unsigned long *parse_given;
static int parse_run(int argc, char **argv)
{
    memset(parse_out, 0, sizeof *parse_out);
    return cli_parse(&parse_cmd, argc, argv, parse_out, parse_given);
}

static int parse_args(const char *const *args, parse_opts_t *o, unsigned long *given, char *msg,
                      size_t cap)
{
    parse_out = o;
    parse_given = given;
    return run_cmd(parse_run, args, msg, cap);
}

START_TEST(parser_every_kind)
{
    parse_opts_t o;
    unsigned long given = 0;
    char msg[512];
    const char *ok[] = {"ptest", "--flag", "--n", "-5", "--u", "4000000000", "--x", "1.5",
                        "--v", "-1,0.25", "--name", "ab", "--choice", "green", "--dep", "z",
                        NULL};
    ck_assert_int_eq(parse_args(ok, &o, &given, msg, sizeof msg), 0);
    ck_assert_str_eq(msg, "");
    ck_assert_int_eq(o.flag, 1);
    ck_assert_int_eq(o.n, -5);
    ck_assert_uint_eq(o.u, 4000000000u);
    ck_assert(o.x == 1.5 && o.v[0] == -1.0 && o.v[1] == 0.25);
    ck_assert_str_eq(o.name, "ab");
    ck_assert_int_eq(o.choice, 1);
    ck_assert_uint_eq(given, 0xffu);
    ck_assert(cli_given(&parse_cmd, given, "--x") && !cli_given(&parse_cmd, 1u, "--x"));
    /* each refusal: CLI_BAD, one line naming the option and what is allowed */
    static const struct {
        const char *a[6];
        const char *want;
    } bad[] = {
        {{"ptest", "--n", "6", NULL}, "--n: '6' is not an integer in [-5, 5]"},
        {{"ptest", "--n", "1", "--u", "0", NULL}, "--u: '0' is not an integer in [1, 4000000000]"},
        {{"ptest", "--n", "1", "--u", "-1", NULL}, "--u: '-1' is not an integer"},
        {{"ptest", "--n", "1", "--x", "nan", NULL}, "--x: 'nan' is not a number in [0.5, 1.5]"},
        {{"ptest", "--n", "1", "--v", "0", NULL}, "--v: '0' is not 2 comma-separated numbers"},
        {{"ptest", "--n", "1", "--name", "abcde", NULL}, "--name: 'abcde' is not a name of 1 to 4"},
        {{"ptest", "--n", "1", "--name", "", NULL}, "--name: '' is not a name"},
        {{"ptest", "--n", "1", "--choice", "blue", NULL},
         "--choice: 'blue' is not one of red|green"},
        {{"ptest", "--n", "1", "--name", "-x", NULL}, "--name: missing value"},
        {{"ptest", "--n", "--flag", NULL}, "--n: missing value"},
        {{"ptest", "--n", "1", "--name", NULL}, "--name: missing value"},
        {{"ptest", "--n", "1", "--bogus", NULL}, "unknown option '--bogus'"},
        {{"ptest", "--n", "1", "--bogus", "1", NULL}, "unknown option '--bogus'"},
        {{"ptest", "--n", "1", "word", NULL}, "unexpected argument 'word'"},
        {{"ptest", "--flag", NULL}, "--n is required"},
        {{"ptest", "--n", "1", "--dep", "z", NULL}, "--dep: needs --name"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        given = 12345;
        ck_assert_int_eq(parse_args(bad[k].a, &o, &given, msg, sizeof msg), CLI_BAD);
        ck_assert_uint_eq(given, 12345); /* untouched on error */
        ck_assert_msg(strncmp(msg, "rlarm ptest: ", 13) == 0 && strstr(msg, bad[k].want) &&
                          strchr(msg, '\n') == msg + strlen(msg) - 1,
                      "want '%s' in one line, got '%s'", bad[k].want, msg);
    }
    /* --help and -h anywhere: the usage on stdout, nothing on stderr, no exit() */
    const char *h1[] = {"ptest", "-h", NULL}, *h2[] = {"ptest", "--n", "99", "--help", NULL};
    ck_assert_int_eq(parse_args(h1, &o, NULL, msg, sizeof msg), CLI_HELP);
    ck_assert_int_eq(parse_args(h2, &o, NULL, msg, sizeof msg), CLI_HELP);
    ck_assert_str_eq(msg, "");
    ck_assert_int_eq(cli_exit(CLI_HELP), 0);
    ck_assert_int_eq(cli_exit(CLI_BAD), EXIT_BADARG);
}
END_TEST

/* The slips of the hand-written parsers, each through the real command. */
START_TEST(command_option_slips)
{
    char run[128], msg[2048];
    snprintf(run, sizeof run, "%s/run", dir);
    /* -h and --help: exit 0 and nothing on stderr for every command */
    for (size_t i = 0; i < cli_n_cmds; i++)
        for (int h = 0; h < 2; h++) {
            const char *a[] = {cli_cmds[i]->name, h ? "--help" : "-h", NULL};
            ck_assert_int_eq(run_cmd(cli_cmds[i]->run, a, msg, sizeof msg), 0);
            ck_assert_msg(msg[0] == '\0', "%s %s: stderr '%s'", a[0], a[1], msg);
        }
    /* train --out --force: a missing value, not a folder called --force */
    const char *f1[] = {"train", "--out", "--force", NULL};
    bad_args(cmd_train, f1, "--out: missing value");
    ck_assert(!exists("--force"));
    /* a trailing unknown option is unknown, not "missing value for --bogus" */
    const char *f2[] = {"train", "--out", run, "--bogus", NULL};
    bad_args(cmd_train, f2, "unknown option '--bogus'");
    /* eval --summary without --out: refused, naming both */
    const char *f3[] = {"eval", "--summary", NULL};
    bad_args(cmd_eval, f3, "--summary: needs --out");
    const char *f4[] = {"eval", "--trace", "motion1", NULL};
    bad_args(cmd_eval, f4, "--trace: needs --out");
    /* one model list: train, simulate and the scenario file name the same values */
    const char *f5[] = {"train", "--model", "stiff", NULL};
    bad_args(cmd_train, f5, "'stiff' is not one of paper|rigid");
    const char *f6[] = {"simulate", "--model", "stiff", NULL};
    bad_args(cmd_simulate, f6, "'stiff' is not one of paper|rigid");
    ck_assert_str_eq(arm_model_name[ARM_MODEL_PAPER], "paper");
    ck_assert_str_eq(arm_model_name[ARM_MODEL_RIGID], "rigid");
    ck_assert_ptr_null(arm_model_name[ARM_MODEL_COUNT]);
    /* the range is named */
    const char *f7[] = {"train", "--cycles", "0", NULL};
    bad_args(cmd_train, f7, "--cycles: '0' is not an integer in [1, 100000]");
    const char *f8[] = {"pil", "--format", "f64", NULL};
    bad_args(cmd_pil, f8, "--format: 'f64' is not one of f32|i16");
    const char *f9[] = {"bench", "--warmup", NULL};
    bad_args(cmd_bench, f9, "--warmup: missing value");
    const char *f10[] = {"cspace", "--scenario", "--help2", NULL};
    bad_args(cmd_cspace, f10, "--scenario: missing value");
    ck_assert(!exists(run));
}
END_TEST

/* README.md's command list is `rlarm help --markdown`, from the tables. */
START_TEST(readme_command_list)
{
    static char readme[1 << 17], gen[1 << 16];
    const size_t n = slurp("README.md", (unsigned char *)readme, sizeof readme - 1);
    readme[n] = '\0';
    FILE *f = tmpfile();
    ck_assert_ptr_nonnull(f);
    cli_markdown(f);
    rewind(f);
    const size_t g = fread(gen, 1, sizeof gen - 1, f);
    gen[g] = '\0';
    fclose(f);
    const char *begin = strstr(readme, "<!-- generated by `build/rlarm help --markdown`");
    ck_assert_msg(begin != NULL, "README.md: no generated command list");
    ck_assert_msg(strncmp(begin, gen, g) == 0 && strncmp(begin + g, "\n<!-- end -->", 13) == 0,
                  "README.md's command list differs from `build/rlarm help --markdown`: "
                  "paste its output between the markers");
}
END_TEST

/* Every status of the trainer's libraries and of the core has its own name, which
 * starts with the code's identifier; a code outside the list is "unknown". */
START_TEST(status_names)
{
    static const struct {
        const char *(*name)(int);
        int last;            /* the most negative code */
        const char *prefix;  /* of every name */
    } fam[] = {
        {tbl_strerror, TBL_E_SCENARIO, "TBL_"},
        {pil_strerror, PIL_E_PROTOCOL, "PIL_"},
        {cmac_status_name, CMAC_E_SIZE, "CMAC_"},
        {learner_status_name, LEARNER_E_QUEUE, "LEARNER_"},
        {ctrl_status_name, CTRL_E_CRC, "CTRL_"},
    };
    for (size_t f = 0; f < sizeof fam / sizeof fam[0]; f++) {
        for (int c = 0; c >= fam[f].last; c--) {
            const char *n = fam[f].name(c);
            ck_assert_msg(n && !strncmp(n, fam[f].prefix, strlen(fam[f].prefix)), "%s%d: '%s'",
                          fam[f].prefix, c, n ? n : "(null)");
            for (int d = 0; d > c; d--)
                ck_assert_str_ne(n, fam[f].name(d));
        }
        ck_assert_ptr_nonnull(strstr(fam[f].name(fam[f].last - 1), "unknown"));
        ck_assert_ptr_nonnull(strstr(fam[f].name(1), "unknown"));
    }
    ck_assert_ptr_nonnull(strstr(tbl_strerror(TBL_E_CRC), "TBL_E_CRC"));
    ck_assert_ptr_nonnull(strstr(ctrl_status_name(CTRL_E_LAYOUT), "CTRL_E_LAYOUT"));
    /* the CMAC's cause is kept in a tables file's layout error */
    unsigned char *p = work;
    memcpy(p, good, good_n);
    put_u32(p + OFF_Q, 0); /* q[0] = 0 */
    fix_crc(p, good_n);
    tbl_meta_t m;
    char err[512];
    ck_assert_int_eq(tbl_parse(p, good_n, "f.bin", &m, out_w, CAP, err, sizeof err), TBL_E_LAYOUT);
    ck_assert_msg(strstr(err, "CMAC_E_Q") != NULL, "%s", err);
    p[100] ^= 1; /* a flipped bit behind the stored CRC */
    ck_assert_int_eq(tbl_parse(p, good_n, "f.bin", &m, out_w, CAP, err, sizeof err), TBL_E_CRC);
}
END_TEST

Suite *robust_suite(void)
{
    Suite *s = suite_create("robust");
    TCase *t = tcase_create("files");
    tcase_add_checked_fixture(t, setup, teardown);
    tcase_set_timeout(t, 120);
    tcase_add_test(t, truncated_every_length);
    tcase_add_test(t, every_bit_flip);
    tcase_add_test(t, wrong_version_and_layout);
    tcase_add_test(t, non_finite_values);
    tcase_add_test(t, not_a_tables_file);
    tcase_add_test(t, weights_beyond_bounds);
    tcase_add_test(t, two_joint_constants_differ);
    suite_add_tcase(s, t);
    TCase *c = tcase_create("cli");
    tcase_add_checked_fixture(c, setup, teardown);
    tcase_set_timeout(c, 120);
    tcase_add_test(c, train_bad_options);
    tcase_add_test(c, eval_bad_options);
    tcase_add_test(c, simulate_bad_options);
    tcase_add_test(c, bad_scenario_writes_nothing);
    suite_add_tcase(s, c);
    TCase *o = tcase_create("options");
    tcase_add_checked_fixture(o, setup, teardown);
    tcase_add_test(o, parser_every_kind);
    tcase_add_test(o, command_option_slips);
    tcase_add_test(o, readme_command_list);
    tcase_add_test(o, status_names);
    suite_add_tcase(s, o);
    return s;
}
