/* check_scenario.c - the default scenario, the file reader's validation, the hash. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim/arm.h"
#include "io/scenario_file.h"
#include "sim/scenario.h"
#include "sim/scenario_check.h"

/* Writes text to a fresh temporary file; its path goes into path (size 64). */
static void write_tmp(char *path, const char *text)
{
    strcpy(path, "/tmp/rlarm_scn_XXXXXX");
    int fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    FILE *fp = fdopen(fd, "w");
    ck_assert_ptr_nonnull(fp);
    fputs(text, fp);
    fclose(fp);
}

START_TEST(test_default_valid)
{
    scenario_t s;
    char err[256] = "";
    scn_default(&s);
    ck_assert_int_eq(scn_validate(&s, err, sizeof err), 0);
    ck_assert_int_eq(s.n_obstacles, 3);
    ck_assert(s.model == ARM_MODEL_PAPER && s.dt == 0.02 && s.substep == 0.01);
    ck_assert(s.obs[2].x1 == 0.48 && s.dest[0] == -0.193 && s.tol == 0.03);
}
END_TEST

START_TEST(test_load_good)
{
    static const char text[] =
        "# a complete scenario\n"
        "model = rigid\n"
        "dt = 0.03   # three substeps\n"
        "substep=0.01\n"
        "\n"
        "torque_max = 15\n"
        "max_steps = 50\n"
        "theta1_min = 0.9\n"
        "theta1_max = 5.4\n"
        "theta2_min = -2.2\n"
        "theta2_max = 2.2\n"
        "dest = -0.19, 0.40\n"
        "tol = 0.02\n"
        "check_step = 0.005\n"
        "obstacle = -0.40, -0.06, -0.10, 0.00\n"
        "obstacle = 0.06,0.30,0.30,0.48\r\n";
    char path[64], err[256] = "";
    scenario_t s;
    write_tmp(path, text);
    scn_default(&s);
    int rc = scn_load(&s, path, err, sizeof err);
    unlink(path);
    ck_assert_msg(rc == 0, "%s", err);
    ck_assert(s.model == ARM_MODEL_RIGID && s.dt == 0.03 && s.substep == 0.01);
    ck_assert(s.torque_max == 15.0 && s.max_steps == 50 && s.check_step == 0.005);
    ck_assert(s.th_min[0] == 0.9 && s.th_max[0] == 5.4 && s.th_min[1] == -2.2 &&
              s.th_max[1] == 2.2);
    ck_assert(s.dest[0] == -0.19 && s.dest[1] == 0.40 && s.tol == 0.02);
    ck_assert_int_eq(s.n_obstacles, 2); /* replaced the defaults, not added to them */
    ck_assert(s.obs[1].x0 == 0.06 && s.obs[1].y1 == 0.48);
}
END_TEST

START_TEST(test_load_partial)
{
    char path[64], err[256] = "";
    scenario_t s, d;
    write_tmp(path, "tol = 0.025\n");
    scn_default(&s);
    scn_default(&d);
    ck_assert_int_eq(scn_load(&s, path, err, sizeof err), 0);
    unlink(path);
    d.tol = 0.025;
    ck_assert(memcmp(&s, &d, sizeof s) == 0);
}
END_TEST

/* A bad file: what it holds, the field the message must name, and the line. */
typedef struct {
    const char *text;
    const char *field;
    int line;
} bad_case_t;

static const bad_case_t bad_cases[] = {
    {"dt = 2\n", "dt", 1},                                 /* out of range */
    {"tol = abc\n", "tol", 1},                             /* not a number */
    {"tol = 0.3\n", "tol", 1},                             /* above 0.2 */
    {"tol = 0\n", "tol", 1},
    {"dt = nan\n", "dt", 1},
    {"dt = 0.02 0.01\n", "dt", 1},                         /* junk after the number */
    {"# ok\ncolour = red\n", "colour", 2},                 /* unknown key */
    {"dt = 0.02\nsubstep = 0.03\n", "substep", 2},         /* substep > dt */
    {"substep = 0.015\n", "substep", 1},                   /* dt / substep not whole */
    {"substep = 0.03\n\ndt = 0.02\n", "substep", 1},
    {"tol = 0.02\ntol = 0.03\n", "tol", 2},                /* duplicate scalar */
    {"dest = 0.9, 0.0\n", "dest", 1},                      /* out of range */
    {"dest = 0.01, 0.0\n", "dest", 1},                     /* inside l2 - l1: unreachable */
    {"dest = -0.193\n", "dest", 1},                        /* one number of two */
    {"obstacle = 0.8, 0.8, 1.0, 1.0\n", "obstacle", 1},    /* outside the reachable disc */
    {"obstacle = 0.1, 0.1, 0.0, 0.2\n", "obstacle", 1},    /* x0 > x1 */
    {"obstacle = 0.1, 0.1, 0.2\n", "obstacle", 1},
    /* an obstacle over D blocks both IK solutions: D is unreachable */
    {"tol = 0.02\nobstacle = -0.25, 0.35, -0.15, 0.45\n", "dest", 2},
    {"theta1_min = 3\ntheta1_max = 2\n", "theta1_max", 2},
    {"theta2_max = 4\n", "theta2_max", 1},
    {"max_steps = 10.5\n", "max_steps", 1},
    {"max_steps = 0\n", "max_steps", 1},
    {"model = stiff\n", "model", 1},
    {"dt 0.02\n", "line", 1},                              /* no '=' */
    {"check_step = 0\n", "check_step", 1},
    {"torque_max = -1\n", "torque_max", 1},
};

START_TEST(test_load_bad)
{
    const bad_case_t *c = &bad_cases[_i];
    char path[64], err[256] = "", want[128];
    scenario_t s, before;
    write_tmp(path, c->text);
    scn_default(&s);
    s.tol = 0.029; /* not the default: "unchanged" must mean this struct */
    before = s;
    int rc = scn_load(&s, path, err, sizeof err);
    unlink(path);
    ck_assert_int_eq(rc, -1);
    ck_assert(memcmp(&s, &before, sizeof s) == 0);
    snprintf(want, sizeof want, "%s:%d: %s: ", path, c->line, c->field);
    ck_assert_msg(strncmp(err, want, strlen(want)) == 0, "'%s' does not start '%s'", err, want);
    ck_assert_ptr_null(strchr(err, '\n'));
}
END_TEST

START_TEST(test_too_many_obstacles)
{
    char text[1024] = "", path[64], err[256];
    scenario_t s;
    for (int k = 0; k <= SCN_MAX_OBSTACLES; k++)
        strcat(text, "obstacle = 0.3, -0.3, 0.35, -0.25\n");
    write_tmp(path, text);
    scn_default(&s);
    ck_assert_int_eq(scn_load(&s, path, err, sizeof err), -1);
    unlink(path);
    ck_assert_ptr_nonnull(strstr(err, ": obstacle: "));
    ck_assert_int_eq(s.n_obstacles, 3);
}
END_TEST

START_TEST(test_missing_file)
{
    char err[256] = "";
    scenario_t s;
    scn_default(&s);
    ck_assert_int_eq(scn_load(&s, "/nonexistent/rlarm.scn", err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "/nonexistent/rlarm.scn"));
}
END_TEST

START_TEST(test_validate_in_code)
{
    scenario_t s;
    char err[256];
    scn_default(&s);
    s.substep = 0.03;
    ck_assert_int_eq(scn_validate(&s, err, sizeof err), -1);
    ck_assert(strncmp(err, "substep: ", 9) == 0);
    scn_default(&s);
    s.obs[1].x0 = 0.5; /* x0 > x1 */
    ck_assert_int_eq(scn_validate(&s, err, sizeof err), -1);
    ck_assert(strncmp(err, "obstacle: ", 10) == 0);
}
END_TEST

START_TEST(test_hash)
{
    scenario_t a, b;
    scn_default(&a);
    b = a;
    /* CRC-32 of the canonical text, computed independently with Python's zlib.crc32
     * over "model=0\ndt=0.02\n..." written with %.17g: pins the format. */
    ck_assert_uint_eq(scn_hash(&a), 0x490c9db4ul);
    ck_assert_uint_eq(scn_hash(&a), scn_hash(&b));
    b.obs[2].y1 = 0.1000000001;
    ck_assert_uint_ne(scn_hash(&a), scn_hash(&b));
    b = a;
    b.model = ARM_MODEL_RIGID;
    ck_assert_uint_ne(scn_hash(&a), scn_hash(&b));
    b = a;
    b.max_steps = 101;
    ck_assert_uint_ne(scn_hash(&a), scn_hash(&b));
}
END_TEST

/* The documented default file in tools/scenarios is the built-in default, field for field. */
START_TEST(test_default_file_is_default)
{
    scenario_t a, b;
    char err[256];
    scn_default(&a);
    scn_default(&b);
    b.tol = 0.5; /* every field must come from the file, so start elsewhere */
    b.n_obstacles = 0;
    ck_assert_int_eq(scn_load(&b, "tools/scenarios/default.txt", err, sizeof err), 0);
    ck_assert_uint_eq(scn_hash(&a), scn_hash(&b));
    ck_assert_int_eq(scn_load(&b, "tools/scenarios/soft-arrival.txt", err, sizeof err), 0);
    ck_assert_double_eq(b.arrive_speed, 1.0);
}
END_TEST

/* A NUL byte or an overlong line is refused, never silently cut short; a scenario
 * with no room for a start is refused (training would search for one for ever). */
START_TEST(test_bad_lines_and_no_room)
{
    scenario_t s, before;
    char path[64], err[256];
    scn_default(&s);
    before = s;
    strcpy(path, "/tmp/rlarm_scn_XXXXXX");
    int fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    static const char nul[] = "tol = 0.05\0 # the rest is hidden\ndt = 0.04\n";
    ck_assert_int_eq((int)write(fd, nul, sizeof nul - 1), (int)(sizeof nul - 1));
    close(fd);
    ck_assert_int_eq(scn_load(&s, path, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, ":1: line: holds a NUL byte"));
    unlink(path);
    char text[700];
    memset(text, ' ', sizeof text);
    memcpy(text, "tol = 0.05", 10);
    text[sizeof text - 2] = '\n';
    text[sizeof text - 1] = '\0';
    write_tmp(path, text);
    ck_assert_int_eq(scn_load(&s, path, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, ":1: line: longer than"));
    unlink(path);
    /* a joint box so small around an IK solution that every start is already at D */
    write_tmp(path, "tol = 0.2\ntheta1_min = 3.0\ntheta1_max = 3.3\ntheta2_min = -1.0\n"
                    "theta2_max = -0.7\n");
    ck_assert_int_eq(scn_load(&s, path, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "free starts"));
    unlink(path);
    ck_assert(memcmp(&s, &before, sizeof s) == 0);
}
END_TEST

Suite *scenario_suite(void);

Suite *scenario_suite(void)
{
    Suite *su = suite_create("scenario");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_default_valid);
    tcase_add_test(tc, test_load_good);
    tcase_add_test(tc, test_load_partial);
    tcase_add_test(tc, test_default_file_is_default);
    tcase_add_test(tc, test_bad_lines_and_no_room);
    tcase_add_test(tc, test_hash);
    suite_add_tcase(su, tc);
    TCase *bad = tcase_create("bad files");
    tcase_add_loop_test(bad, test_load_bad, 0, (int)(sizeof bad_cases / sizeof bad_cases[0]));
    tcase_add_test(bad, test_too_many_obstacles);
    tcase_add_test(bad, test_missing_file);
    tcase_add_test(bad, test_validate_in_code);
    suite_add_tcase(su, bad);
    return su;
}
