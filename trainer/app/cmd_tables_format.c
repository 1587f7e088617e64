/* cmd_tables_format.c - `rlarm tables-format`: the tables file's layout as JSON,
 * from TBL_HEADER_FIELDS and TBL_RUN_FIELDS (io/tables.h); tools/tables_format.json
 * is its output. */
#include <stdio.h>

#include "app/cli.h"
#include "app/report.h"
#include "io/tables.h"

#define CMD "tables-format"

const cli_cmd_t cli_tables_format = {
    CMD, "print the tables file's layout as JSON",
    "Prints one JSON object: the magic, version, kinds, models, the header's fields in\n"
    "file order (name, type u32|u64|f32|chr, count, offset, meaning), the header's\n"
    "bytes, then what follows it (the weights, a checkpoint's run record with its\n"
    "fields and bytes, and the CRC-32). tools/rlarm_tables.py reads this (as\n"
    "tools/tables_format.json, which make check compares).",
    NULL, 0, cmd_tables_format};

/* The JSON objects of fields[0..n), offsets from 0; their bytes. */
static unsigned print_fields(const tbl_field_t *fields, unsigned n)
{
    unsigned offset = 0;
    for (unsigned i = 0; i < n; i++) {
        const tbl_field_t *t = &fields[i];
        printf("  {\"name\": \"%s\", \"type\": \"%s\", \"count\": %u, \"offset\": %u, "
               "\"what\": ",
               t->name, t->type, t->count, offset);
        report_json_str(stdout, t->what);
        printf("}%s\n", i + 1 < n ? "," : "");
        offset += t->count * t->bytes;
    }
    return offset;
}

int cmd_tables_format(int argc, char **argv)
{
    const int prc = cli_parse(&cli_tables_format, argc, argv, NULL, NULL);
    if (prc != 0)
        return cli_exit(prc);
    printf("{\"magic\": \"%s\", \"version\": %u, \"kinds\": [\"tables\", \"checkpoint\"],\n",
           TBL_MAGIC, TBL_VERSION);
    fputs(" \"models\": [", stdout);
    for (int m = 0; m < ARM_MODEL_COUNT; m++)
        printf("%s\"%s\"", m ? ", " : "", arm_model_name[m]);
    /* the functions of a cell in order: RLARM_F_V, RLARM_F_MU(j), RLARM_F_SIGMA(j) */
    printf("], \"joints\": %d, ", RLARM_JOINTS);
#if RLARM_GOAL_INPUTS > 0
    /* goal builds only: the two-joint file's JSON stays as it was */
    printf("\"goal_inputs\": %d, ", RLARM_GOAL_INPUTS);
#endif
    fputs("\"functions\": [\"V\"", stdout);
    for (int j = 0; j < RLARM_JOINTS; j++)
        printf(", \"mu%d\"", j + 1);
    for (int j = 0; j < RLARM_JOINTS; j++)
        printf(", \"sigma%d\"", j + 1);
    fputs("],\n \"fields\": [\n", stdout);
    const unsigned head = print_fields(tbl_fields, tbl_n_fields);
    printf(" ],\n \"header_bytes\": %u,\n"
           " \"weights\": \"f32, size * F of them, cell-major: w[cell * F + f]\",\n"
           " \"run_fields\": [\n",
           head);
    const unsigned run = print_fields(tbl_run_fields, tbl_n_run_fields);
    printf(" ],\n \"run_bytes\": %u,\n"
           " \"run_record\": \"checkpoints only, after the weights (offsets from its start)\",\n"
           " \"crc\": \"u32, CRC-32 (IEEE 802.3, zlib's crc32) of every byte before it\"}\n",
           run);
    return 0;
}
