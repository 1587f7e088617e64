/* main.c - build/rlarm: dispatch to the subcommands. */
#include <stdio.h>
#include <string.h>

#include "app/cli.h"

static void usage(FILE *f)
{
    fputs("usage: rlarm COMMAND [OPTIONS]   (rlarm COMMAND --help for each)\n"
          "  simulate  integrate the free arm and print CSV\n"
          "  train     train a preset (case1, case2) and write log, checkpoints, tables\n"
          "  eval      evaluate trained tables from the fixed start set\n"
          "  cspace    print the configuration-space map as CSV\n"
          "  bench     measure training throughput\n"
          "  pil       the firmware's controller in closed loop (host, or qemu: PIL)\n",
          f);
}

int main(int argc, char **argv)
{
    static const struct {
        const char *name;
        int (*run)(int, char **);
    } cmds[] = {{"simulate", cmd_simulate}, {"train", cmd_train}, {"eval", cmd_eval},
                {"cspace", cmd_cspace},     {"bench", cmd_bench},
                {"pil", cmd_pil}};
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? EXIT_BADARG : 0;
    }
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (!strcmp(argv[1], cmds[i].name))
            return cmds[i].run(argc - 1, argv + 1);
    fprintf(stderr, "rlarm: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return EXIT_BADARG;
}
