/* cli.c - the one option parser, and the usage and command list printed from the
 * option tables (see cli.h). */
#include "app/cli.h"

#include "io/numlist.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

const cli_cmd_t *const cli_cmds[] = {&cli_simulate, &cli_train,         &cli_eval,  &cli_summary,
                                     &cli_cspace,   &cli_scenario,      &cli_bench, &cli_pil,
                                     &cli_tables_format};
const size_t cli_n_cmds = sizeof cli_cmds / sizeof cli_cmds[0];

static void vline(const char *cmd, const char *fmt, va_list ap)
{
    fprintf(stderr, "rlarm %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

int cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vline(cmd, fmt, ap);
    va_end(ap);
    return EXIT_BADARG;
}

int cli_fail(const char *cmd, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vline(cmd, fmt, ap);
    va_end(ap);
    return code;
}

int cli_exit(int parse_rc)
{
    return parse_rc == CLI_HELP ? 0 : EXIT_BADARG;
}

/* A bound as the user types it: whole numbers without an exponent. */
static void put_num(char *buf, size_t cap, double x)
{
    if (x == floor(x) && fabs(x) < 1e15)
        snprintf(buf, cap, "%.0f", x);
    else
        snprintf(buf, cap, "%g", x);
}

/* "[lo, hi]" of an option. */
static void range_text(const cli_opt_t *o, char *buf, size_t cap)
{
    char lo[32], hi[32];
    put_num(lo, sizeof lo, o->lo);
    put_num(hi, sizeof hi, o->hi);
    snprintf(buf, cap, "[%s, %s]", lo, hi);
}

/* "a|b|c" of an enum option. */
static void choices_text(const cli_opt_t *o, char *buf, size_t cap)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int k = 0; o->choices[k] && n < cap; k++)
        n += (size_t)snprintf(buf + n, cap - n, "%s%s", k ? "|" : "", o->choices[k]);
}

/* What the option's value must be, for errors and the usage. */
static void allowed_text(const cli_opt_t *o, char *buf, size_t cap)
{
    char r[80], ch[200];
    switch (o->kind) {
    case CLI_INT:
    case CLI_UINT:
        range_text(o, r, sizeof r);
        snprintf(buf, cap, "an integer in %s", r);
        break;
    case CLI_DOUBLE:
        range_text(o, r, sizeof r);
        snprintf(buf, cap, "a number in %s", r);
        break;
    case CLI_DOUBLES:
        range_text(o, r, sizeof r);
        snprintf(buf, cap, "%d comma-separated numbers, each in %s", o->count, r);
        break;
    case CLI_STRING:
        snprintf(buf, cap, "a name of 1 to %.0f characters", o->hi);
        break;
    case CLI_ENUM:
        choices_text(o, ch, sizeof ch);
        snprintf(buf, cap, "one of %s", ch);
        break;
    default:
        snprintf(buf, cap, "no value");
        break;
    }
}

/* The value text into the destination. 0, or -1 when it is not allowed. */
static int store(const cli_opt_t *o, const char *v, char *dest)
{
    void *d = dest + o->offset;
    char *end;
    switch (o->kind) {
    case CLI_INT:
    case CLI_UINT: {
        errno = 0;
        const long x = strtol(v, &end, 10);
        if (end == v || *end != '\0' || errno != 0 || (double)x < o->lo || (double)x > o->hi)
            return -1;
        if (o->kind == CLI_INT)
            *(long *)d = x;
        else
            *(uint32_t *)d = (uint32_t)x;
        return 0;
    }
    case CLI_DOUBLE: {
        double x;
        if (numlist_parse(v, 1, 0, &x) != 0 || x < o->lo || x > o->hi)
            return -1;
        *(double *)d = x;
        return 0;
    }
    case CLI_DOUBLES: {
        double x[CLI_MAX_COUNT] = {0};
        if (o->count < 1 || o->count > CLI_MAX_COUNT || numlist_parse(v, o->count, 0, x) != 0)
            return -1;
        for (int k = 0; k < o->count; k++)
            if (x[k] < o->lo || x[k] > o->hi)
                return -1;
        memcpy(d, x, sizeof x[0] * (size_t)o->count);
        return 0;
    }
    case CLI_STRING:
        if (v[0] == '\0' || (double)strlen(v) > o->hi)
            return -1;
        *(const char **)d = v;
        return 0;
    case CLI_ENUM:
        for (int k = 0; o->choices[k]; k++)
            if (!strcmp(v, o->choices[k])) {
                *(int *)d = k;
                return 0;
            }
        return -1;
    default:
        *(int *)d = 1;
        return 0;
    }
}

static int is_help(const char *a)
{
    return !strcmp(a, "--help") || !strcmp(a, "-h");
}

static const cli_opt_t *find(const cli_cmd_t *c, const char *name)
{
    for (size_t k = 0; k < c->n_opts; k++)
        if (!strcmp(c->opts[k].name, name))
            return &c->opts[k];
    return NULL;
}

int cli_parse(const cli_cmd_t *c, int argc, char **argv, void *dest, unsigned long *given)
{
    unsigned long seen = 0;
    char allowed[300];
    for (int i = 1; i < argc; i++)
        if (is_help(argv[i])) {
            cli_usage(stdout, c);
            return CLI_HELP;
        }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] != '-')
            return cli_fail(c->name, CLI_BAD, "unexpected argument '%s' (see --help)", a);
        const cli_opt_t *o = find(c, a);
        if (!o)
            return cli_fail(c->name, CLI_BAD, "unknown option '%s' (see --help)", a);
        allowed_text(o, allowed, sizeof allowed);
        const char *v = "";
        if (o->kind != CLI_FLAG) {
            /* A value that is itself an option is a forgotten value, not a name:
             * "--out --force" must not make a folder called "--force". */
            if (i + 1 >= argc || !strncmp(argv[i + 1], "--", 2) ||
                (o->kind == CLI_STRING && argv[i + 1][0] == '-'))
                return cli_fail(c->name, CLI_BAD, "%s: missing value (allowed: %s)", a, allowed);
            v = argv[++i];
        }
        if (store(o, v, dest) != 0)
            return cli_fail(c->name, CLI_BAD, "%s: '%s' is not %s", a, v, allowed);
        seen |= 1ul << (o - c->opts);
    }
    for (size_t k = 0; k < c->n_opts; k++) {
        const cli_opt_t *o = &c->opts[k];
        if (o->required && !(seen & 1ul << k))
            return cli_fail(c->name, CLI_BAD, "%s is required (see --help)", o->name);
        const cli_opt_t *n = o->needs ? find(c, o->needs) : NULL;
        if (n && (seen & 1ul << k) && !(seen & 1ul << (n - c->opts)))
            return cli_fail(c->name, CLI_BAD, "%s: needs %s %s beside it", o->name, n->name,
                            n->value ? n->value : "");
    }
    if (given)
        *given = seen;
    return 0;
}

int cli_given(const cli_cmd_t *c, unsigned long given, const char *name)
{
    const cli_opt_t *o = find(c, name);
    return o && (given & 1ul << (o - c->opts)) != 0;
}

/* "--name VALUE" as the usage shows it. */
static void synopsis_item(const cli_opt_t *o, char *buf, size_t cap)
{
    char ch[200];
    if (o->kind == CLI_FLAG) {
        snprintf(buf, cap, "%s", o->name);
    } else if (o->kind == CLI_ENUM) {
        choices_text(o, ch, sizeof ch);
        snprintf(buf, cap, "%s %s", o->name, ch);
    } else {
        snprintf(buf, cap, "%s %s", o->name, o->value);
    }
}

/* The option's help line with its allowed values and needs. */
static void help_text(const cli_opt_t *o, char *buf, size_t cap)
{
    char allowed[300];
    allowed_text(o, allowed, sizeof allowed);
    int n = snprintf(buf, cap, "%s", o->help);
    if (o->kind != CLI_FLAG && o->kind != CLI_ENUM && o->kind != CLI_STRING && n >= 0 &&
        (size_t)n < cap)
        n += snprintf(buf + n, cap - (size_t)n, "; %s", allowed);
    if (o->required && n >= 0 && (size_t)n < cap)
        n += snprintf(buf + n, cap - (size_t)n, "; required");
    if (o->needs && n >= 0 && (size_t)n < cap)
        snprintf(buf + n, cap - (size_t)n, "; needs %s", o->needs);
}

#define USAGE_WIDTH 92

/* text from column `col` on, broken at spaces before USAGE_WIDTH, each further line
 * indented to col; ends the line. */
static void wrap(FILE *f, const char *text, int col)
{
    const int room = USAGE_WIDTH - col;
    while ((int)strlen(text) > room) {
        int cut = room;
        while (cut > 0 && text[cut] != ' ')
            cut--;
        if (cut == 0)
            break;
        fprintf(f, "%.*s\n%*s", cut, text, col, "");
        text += cut + 1;
    }
    fprintf(f, "%s\n", text);
}

void cli_usage(FILE *f, const cli_cmd_t *c)
{
    char item[256], help[600];
    int col = fprintf(f, "usage: rlarm %s", c->name);
    const int indent = col;
    for (size_t k = 0; k < c->n_opts; k++) {
        const cli_opt_t *o = &c->opts[k];
        synopsis_item(o, item, sizeof item);
        const int w = (int)strlen(item) + (o->required ? 0 : 2) + 1;
        if (col + w > USAGE_WIDTH) {
            col = fprintf(f, "\n%*s", indent, "") - 1;
        }
        col += fprintf(f, o->required ? " %s" : " [%s]", item);
    }
    fprintf(f, "\n%s\noptions:\n", c->about);
    for (size_t k = 0; k < c->n_opts; k++) {
        synopsis_item(&c->opts[k], item, sizeof item);
        help_text(&c->opts[k], help, sizeof help);
        if (strlen(item) > 24)
            fprintf(f, "  %s\n%*s", item, 27, "");
        else
            fprintf(f, "  %-24s ", item);
        wrap(f, help, 27);
    }
    fprintf(f, "  %-24s %s\n", "-h, --help", "this text");
}

/* s in a Markdown table cell: '|' escaped; outside a code span also '<' and '>'
 * (they would start HTML). */
static void md_cell(FILE *f, const char *s, int code)
{
    for (; *s; s++) {
        if (*s == '|')
            fputc('\\', f);
        if (!code && (*s == '<' || *s == '>'))
            fputs(*s == '<' ? "&lt;" : "&gt;", f);
        else
            fputc(*s, f);
    }
}

void cli_markdown(FILE *f)
{
    char item[256], help[600];
    fputs("<!-- generated by `build/rlarm help --markdown` from the option tables of "
          "trainer/app/cmd_*.c; make check compares -->\n",
          f);
    for (size_t i = 0; i < cli_n_cmds; i++) {
        const cli_cmd_t *c = cli_cmds[i];
        fprintf(f, "\n`build/rlarm %s`: %s\n\n| option | meaning |\n|---|---|\n", c->name,
                c->summary);
        for (size_t k = 0; k < c->n_opts; k++) {
            synopsis_item(&c->opts[k], item, sizeof item);
            help_text(&c->opts[k], help, sizeof help);
            fputs("| `", f);
            md_cell(f, item, 1);
            fputs("` | ", f);
            md_cell(f, help, 0);
            fputs(" |\n", f);
        }
    }
}
