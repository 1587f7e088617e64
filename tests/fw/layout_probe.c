/* layout_probe.c - compiles a generated tables header against the firmware's
 * configuration and nothing else: tools/fw_check.py expects this to FAIL for a
 * header made for another layout (static assertions, #error). */
#include "rlarm_ctrl.h"
#include "rlarm_tables_gen.h"

const ctrl_tables_t *rlarm_probe(void);
const ctrl_tables_t *rlarm_probe(void)
{
    return &rlarm_tables;
}
