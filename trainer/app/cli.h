/*
 * cli.h - the subcommands of build/rlarm and their options.
 *
 * Every subcommand has one table of its options (cli_opt_t: name, kind, range or
 * allowed values, destination field, help text) in its cmd_*.c. One parser reads
 * every table (cli_parse), and --help / -h, `rlarm help` and `rlarm help
 * --markdown` (the README's command list, checked by make check) print from them.
 *
 * Every subcommand returns its exit code: 0 success, 1 a run-time failure
 * (I/O), 2 bad arguments or a bad input file (EXIT_BADARG). Errors are one line on
 * stderr, "rlarm CMD: ...", naming the option or field and its allowed range.
 */
#ifndef RLARM_CLI_H
#define RLARM_CLI_H

#include <stddef.h>
#include <stdio.h>

#define EXIT_BADARG 2
#define CLI_MAX_COUNT 8 /* numbers in one CLI_DOUBLES value, at most */

/* What an option's value is, and the type of its destination field. */
typedef enum {
    CLI_FLAG,    /* no value; int, set to 1 */
    CLI_INT,     /* a decimal integer in [lo, hi]; long */
    CLI_UINT,    /* a decimal integer in [lo, hi], lo >= 0; uint32_t */
    CLI_DOUBLE,  /* a finite number in [lo, hi]; double */
    CLI_DOUBLES, /* `count` comma-separated finite numbers, each in [lo, hi]; double[count] */
    CLI_STRING,  /* a text of 1 to hi characters (a file or folder name); const char * */
    CLI_ENUM     /* one of `choices`; int, the index of the choice */
} cli_kind_t;

typedef struct {
    const char *name;           /* "--seed" */
    cli_kind_t kind;            /* what the value is */
    const char *value;          /* the value's name in the usage ("N", "FILE"); NULL: FLAG, ENUM */
    size_t offset;              /* destination: offsetof(the command's options struct, field) */
    double lo, hi;              /* INT, UINT, DOUBLE(S): allowed range; STRING: at most hi chars */
    int count;                  /* DOUBLES: how many numbers, 1..CLI_MAX_COUNT */
    const char *const *choices; /* ENUM: the allowed values, NULL-terminated */
    const char *needs;          /* an option this one needs beside it, or NULL */
    int required;               /* 1: the command needs this option */
    const char *help;           /* one line: what it sets, and its default */
} cli_opt_t;

/* A subcommand: its options and what it does. */
typedef struct {
    const char *name;     /* "train" */
    const char *summary;  /* one line for `rlarm help` and the README */
    const char *about;    /* the --help text after the usage line */
    const cli_opt_t *opts; /* its options */
    size_t n_opts;        /* how many */
    int (*run)(int argc, char **argv); /* argv[0] is the command's name */
} cli_cmd_t;

/* The subcommands, in the order `rlarm help` lists them. */
extern const cli_cmd_t cli_simulate, cli_train, cli_eval, cli_summary, cli_cspace, cli_scenario,
    cli_tables_format, cli_bench, cli_pil;
extern const cli_cmd_t *const cli_cmds[];
extern const size_t cli_n_cmds;

int cmd_simulate(int argc, char **argv);
int cmd_train(int argc, char **argv);
int cmd_eval(int argc, char **argv);
int cmd_summary(int argc, char **argv);
int cmd_scenario(int argc, char **argv);
int cmd_tables_format(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_cspace(int argc, char **argv);
int cmd_pil(int argc, char **argv);

/* cli_parse's results besides 0. */
#define CLI_HELP 1  /* --help or -h: the usage is on stdout; exit 0 */
#define CLI_BAD (-1) /* a usage error, printed on stderr; exit EXIT_BADARG */

/* Parse argv[1..argc) of command c into the struct at dest (defaults already in
 * it), by c's table: 0, CLI_HELP or CLI_BAD. Each option given sets bit k of
 * *given (k its index in the table; given may be NULL). Refused, each with one line
 * naming the option: an unknown option, an argument that is no option, a missing
 * value (the end of argv, or a value that is itself an option: "--out --force"),
 * a value out of its range or not among the choices, a required option missing,
 * an option without the option it needs. */
int cli_parse(const cli_cmd_t *c, int argc, char **argv, void *dest, unsigned long *given);

/* 1 when option `name` of c is among the bits of given (from cli_parse). */
int cli_given(const cli_cmd_t *c, unsigned long given, const char *name);

/* The exit code for a cli_parse result other than 0: 0 for CLI_HELP, else EXIT_BADARG. */
int cli_exit(int parse_rc);

/* c's usage, from its table. */
void cli_usage(FILE *f, const cli_cmd_t *c);

/* The README's command list, from every table (`rlarm help --markdown`). */
void cli_markdown(FILE *f);

/* Print "rlarm CMD: <message>" and a newline on stderr; returns EXIT_BADARG. */
int cli_error(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The same line; returns code (1 for a run-time failure). */
int cli_fail(const char *cmd, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif /* RLARM_CLI_H */
