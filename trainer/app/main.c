/* main.c - build/rlarm: dispatch to the subcommands; `rlarm help`. */
#include <stdio.h>
#include <string.h>

#include "app/cli.h"

static void usage(FILE *f)
{
    fputs("usage: rlarm COMMAND [OPTIONS]   (rlarm COMMAND --help for each)\n", f);
    for (size_t i = 0; i < cli_n_cmds; i++)
        fprintf(f, "  %-9s %s\n", cli_cmds[i]->name, cli_cmds[i]->summary);
    fputs("  help      this list; help COMMAND: its options; help --markdown: the README's "
          "command list\n",
          f);
}

static const cli_cmd_t *lookup(const char *name)
{
    for (size_t i = 0; i < cli_n_cmds; i++)
        if (!strcmp(name, cli_cmds[i]->name))
            return cli_cmds[i];
    return NULL;
}

/* rlarm help [COMMAND | --markdown] */
static int help(int argc, char **argv)
{
    if (argc < 3) {
        usage(stdout);
        return 0;
    }
    if (argc == 3 && !strcmp(argv[2], "--markdown")) {
        cli_markdown(stdout);
        return 0;
    }
    const cli_cmd_t *c = argc == 3 ? lookup(argv[2]) : NULL;
    if (!c)
        return cli_error("help", "'%s' is not a command (allowed: a command, or --markdown)",
                         argv[2]);
    cli_usage(stdout, c);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return EXIT_BADARG;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help"))
        return help(argc, argv);
    const cli_cmd_t *c = lookup(argv[1]);
    if (c)
        return c->run(argc - 1, argv + 1);
    fprintf(stderr, "rlarm: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return EXIT_BADARG;
}
