/* check_train.c - reproducibility, resume, learning progress, the tables file. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app/cli.h"
#include "rlarm_ctrl.h"
#include "io/scenario_file.h"
#include "io/tables.h"
#include "learn/train.h"

static scenario_t scn;
static preset_t p2;
static float wa[RLARM_CMAC_CAPACITY * RLARM_FUNCS], wb[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
static char dir[64];

static void setup(void)
{
    scn_default(&scn);
    ck_assert_int_eq(preset_get("case2", &scn, 0, &p2), 0);
    snprintf(dir, sizeof dir, "/tmp/rlarm_check_XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(dir));
}

static void teardown(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
}

static void run_cycles(trainer_t *t, int cycles, uint32_t trials, train_stats_t *st)
{
    for (int c = 0; c < cycles; c++) {
        memset(&st[c], 0, sizeof st[c]);
        trainer_cycle(t, trials, &st[c]);
    }
}

/* Same seed and configuration: bit-identical tables and counts; another seed differs. */
START_TEST(bit_identical)
{
    static trainer_t a, b;
    train_stats_t sa[2], sb[2];
    trainer_init(&a, &scn, &p2, wa, 11, 1);
    trainer_init(&b, &scn, &p2, wb, 11, 1);
    run_cycles(&a, 2, 300, sa);
    run_cycles(&b, 2, 300, sb);
    ck_assert_mem_eq(wa, wb, sizeof(float) * p2.layout.size * RLARM_FUNCS);
    ck_assert_mem_eq(sa, sb, sizeof sa);
    trainer_init(&b, &scn, &p2, wb, 12, 1);
    run_cycles(&b, 2, 300, sb);
    ck_assert(memcmp(wa, wb, sizeof(float) * p2.layout.size * RLARM_FUNCS) != 0);
}
END_TEST

/* Training measurably improves: the last of 12 short cycles has more than twice the
 * successes of the first (cycle 1 is near 10%; it climbs past 40% by cycle 12). */
START_TEST(learns)
{
    static trainer_t t;
    train_stats_t st[12];
    trainer_init(&t, &scn, &p2, wa, 3, 1);
    run_cycles(&t, 12, 500, st);
    ck_assert_uint_gt(st[11].successes, 2 * st[0].successes);
    ck_assert_uint_lt(st[11].obstacle_hits + st[11].limit_hits,
                      st[0].obstacle_hits + st[0].limit_hits);
}
END_TEST

static int train(const char *extra1, const char *extra2, const char *cycles, const char *out)
{
    /* cmd_train takes char **, as main's argv; give it writable copies */
    static char buf[16][128];
    const char *args[] = {"train", "--trials", "200", "--checkpoint-every", "2", "--cycles",
                          cycles, "--out", out, extra1, extra2};
    char *argv[16];
    int n = 0;
    for (size_t i = 0; i < sizeof args / sizeof args[0]; i++) {
        if (!args[i])
            continue;
        snprintf(buf[n], sizeof buf[n], "%s", args[i]);
        argv[n] = buf[n];
        n++;
    }
    argv[n] = NULL;
    return cmd_train(n, argv);
}

static long slurp(const char *path, char *buf, long cap)
{
    FILE *f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    const long n = (long)fread(buf, 1, (size_t)cap, f);
    fclose(f);
    return n;
}

/* The log without its last column (wall_s, the only one that may differ). */
static void strip_wall(char *s)
{
    char *r = s, *w = s;
    while (*r) {
        char *nl = strchr(r, '\n');
        char *end = nl ? nl : r + strlen(r);
        char *comma = end;
        while (comma > r && *comma != ',')
            comma--;
        const size_t keep = (size_t)(comma > r ? comma - r : end - r);
        memmove(w, r, keep);
        w += keep;
        *w++ = '\n';
        r = nl ? nl + 1 : end;
    }
    *w = '\0';
}

/* Resume from a checkpoint equals the uninterrupted run: tables bit for bit, and the
 * log but for wall_s. The interrupted run had written one cycle past its checkpoint,
 * as a kill between checkpoints leaves it. */
START_TEST(resume_equals_uninterrupted)
{
    static char a[1 << 20], b[1 << 20], la[1 << 16], lb[1 << 16];
    char da[96], db[96], pa[128], pb[128];
    snprintf(da, sizeof da, "%s/a", dir);
    snprintf(db, sizeof db, "%s/b", dir);
    ck_assert_int_eq(train(NULL, NULL, "5", da), 0);
    /* another run's checkpoint under this run's log is refused: the log's rows are
     * not the ones it was written after */
    char ck[128], keep[128], cmd[512];
    snprintf(ck, sizeof ck, "%s/checkpoint.bin", db);
    snprintf(keep, sizeof keep, "%s/keep.bin", dir);
    ck_assert_int_eq(train(NULL, NULL, "2", db), 0);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", ck, keep);
    ck_assert_int_eq(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "rm -r '%s'", db);
    ck_assert_int_eq(system(cmd), 0);
    ck_assert_int_eq(train("--seed", "9", "3", db), 0);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", keep, ck);
    ck_assert_int_eq(system(cmd), 0);
    ck_assert_int_eq(train("--resume", NULL, "5", db), EXIT_BADARG);
    /* a run killed after its cycle-2 checkpoint, with cycle 3's row in the log */
    ck_assert_int_eq(train("--force", NULL, "2", db), 0);
    snprintf(cmd, sizeof cmd, "sed -n 4p '%s/log.csv' >> '%s/log.csv' && rm '%s/tables.bin'", da,
             db, db);
    ck_assert_int_eq(system(cmd), 0);
    ck_assert_int_eq(train("--resume", NULL, "5", db), 0);

    snprintf(pa, sizeof pa, "%s/tables.bin", da);
    snprintf(pb, sizeof pb, "%s/tables.bin", db);
    const long na = slurp(pa, a, sizeof a), nb = slurp(pb, b, sizeof b);
    ck_assert_int_eq(na, nb);
    ck_assert_mem_eq(a, b, (size_t)na);
    snprintf(pa, sizeof pa, "%s/log.csv", da);
    snprintf(pb, sizeof pb, "%s/log.csv", db);
    la[slurp(pa, la, sizeof la - 1)] = '\0';
    lb[slurp(pb, lb, sizeof lb - 1)] = '\0';
    strip_wall(la);
    strip_wall(lb);
    ck_assert_str_eq(la, lb);
}
END_TEST

/* Without --force an existing run is not replaced; bad options exit 2. */
START_TEST(refuses_overwrite_and_bad_args)
{
    char da[96];
    snprintf(da, sizeof da, "%s/a", dir);
    ck_assert_int_eq(train(NULL, NULL, "1", da), 0);
    ck_assert_int_eq(train(NULL, NULL, "1", da), EXIT_BADARG);
    ck_assert_int_eq(train("--preset", "case3", "1", da), EXIT_BADARG);
    ck_assert_int_eq(train("--size", "5000", "1", da), EXIT_BADARG);
    ck_assert_int_eq(train("--seed", "-4", "1", da), EXIT_BADARG);
    ck_assert_int_eq(train(NULL, NULL, "0", da), EXIT_BADARG);
}
END_TEST

/* Save and load give back every field and weight; a flipped byte is refused. */
START_TEST(tables_round_trip)
{
    static trainer_t t;
    train_stats_t st;
    memset(&st, 0, sizeof st);
    trainer_init(&t, &scn, &p2, wa, 5, 1);
    trainer_cycle(&t, 100, &st);
    tbl_meta_t m, back;
    memset(&m, 0, sizeof m);
    m.kind = TBL_KIND_CHECKPOINT;
    m.layout = p2.layout;
    strcpy(m.preset, "case2");
    m.params = p2.params;
    m.seed = 5;
    m.cycles = 1;
    m.prng = t.agent.prng;
    m.dt = 0.02f;
    m.torque_max = 20.0f;
    m.run.trials = 100;
    m.run.log_crc = 0xDEADBEEFu;
    m.run.log_bytes = 12345u;
    char path[128], err[256];
    snprintf(path, sizeof path, "%s/t.bin", dir);
    ck_assert_int_eq(tbl_save(path, &m, wa, err, sizeof err), 0);
    ck_assert_int_eq(tbl_load(path, &back, wb, sizeof wb / sizeof wb[0], err, sizeof err), 0);
    ck_assert_mem_eq(wa, wb, sizeof(float) * p2.layout.size * RLARM_FUNCS);
    ck_assert_uint_eq(back.prng.state, t.agent.prng.state);
    ck_assert_uint_eq(back.layout.size, 20736u);
    ck_assert_str_eq(back.preset, "case2");
    /* the checkpoint's run record */
    ck_assert_uint_eq(back.run.trials, 100u);
    ck_assert_uint_eq(back.run.log_crc, 0xDEADBEEFu);
    ck_assert_uint_eq(back.run.log_bytes, 12345u);
    FILE *f = fopen(path, "r+b");
    ck_assert_ptr_nonnull(f);
    fseek(f, 5000, SEEK_SET);
    const int c = fgetc(f);
    fseek(f, 5000, SEEK_SET);
    fputc(c ^ 0x10, f);
    fclose(f);
    ck_assert_int_eq(tbl_load(path, &back, wb, sizeof wb / sizeof wb[0], err, sizeof err),
                     TBL_E_CRC);
    ck_assert_ptr_nonnull(strstr(err, "CRC"));
}
END_TEST

START_TEST(crc32_check_value)
{
    ck_assert_uint_eq(ctrl_crc32(0, "123456789", 9), 0xCBF43926u);
}
END_TEST

Suite *train_suite(void)
{
    Suite *s = suite_create("train");
    TCase *c = tcase_create("core");
    tcase_add_checked_fixture(c, setup, teardown);
    tcase_set_timeout(c, 120);
    tcase_add_test(c, bit_identical);
    tcase_add_test(c, learns);
    tcase_add_test(c, resume_equals_uninterrupted);
    tcase_add_test(c, refuses_overwrite_and_bad_args);
    tcase_add_test(c, tables_round_trip);
    tcase_add_test(c, crc32_check_value);
    suite_add_tcase(s, c);
    return s;
}
