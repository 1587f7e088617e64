/*
 * cli.h - the subcommands of build/rlarm and the argument parsing they share.
 *
 * Every subcommand returns its exit code: 0 success, 1 a run-time failure
 * (I/O), 2 bad arguments or a bad input file. Errors are one line on stderr,
 * "rlarm CMD: ...", naming the argument or field and its allowed range.
 */
#ifndef RLARM_CLI_H
#define RLARM_CLI_H

#define EXIT_BADARG 2

int cmd_simulate(int argc, char **argv);
int cmd_train(int argc, char **argv);
int cmd_eval(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_cspace(int argc, char **argv);
int cmd_pil(int argc, char **argv);

/* Print "rlarm CMD: <message>" and a newline on stderr; returns EXIT_BADARG. */
int cli_error(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Parse a finite double in [lo, hi] from text. 0 on success; otherwise prints
 * "rlarm CMD: NAME: ..." with the allowed range and returns -1. */
int cli_double(const char *cmd, const char *name, const char *text, double lo, double hi,
               double *out);

/* Parse an integer in [lo, hi]; as cli_double. */
int cli_long(const char *cmd, const char *name, const char *text, long lo, long hi, long *out);

/* Parse exactly n comma-separated finite doubles, each in [lo, hi]; as cli_double. */
int cli_doubles(const char *cmd, const char *name, const char *text, int n, double lo,
                double hi, double *out);

/* The value of option argv[*i] ("--name VALUE"): advances *i and returns the value,
 * or prints "missing value for --name" and returns NULL. */
const char *cli_value(const char *cmd, int argc, char **argv, int *i);

#endif /* RLARM_CLI_H */
