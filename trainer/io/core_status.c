/* core_status.c - see core_status.h. */
#include "io/core_status.h"

#include "rlarm_cmac.h"
#include "rlarm_ctrl.h"
#include "rlarm_learner.h"

/* table[-code] of a table of n names, or "unknown code". */
static const char *lookup(const char *const *table, int n, int code)
{
    return code <= 0 && code > -n ? table[-code] : "unknown code";
}

const char *cmac_status_name(int code)
{
    static const char *const t[] = {
        [-CMAC_OK] = "CMAC_OK",
        [-CMAC_E_Q] = "CMAC_E_Q (some q[i] is 0 or above 65535)",
        [-CMAC_E_WIDTH] = "CMAC_E_WIDTH (some width[i] not finite and > 0, or lo[i] not finite)",
        [-CMAC_E_SIZE] = "CMAC_E_SIZE (size 0, above capacity, or hashed and not a power of 2)",
    };
    return lookup(t, (int)(sizeof t / sizeof t[0]), code);
}

const char *learner_status_name(int code)
{
    static const char *const t[] = {
        [-LEARNER_OK] = "LEARNER_OK",
        [-LEARNER_E_RATE] = "LEARNER_E_RATE (alpha or a joint's beta not in [0, 1])",
        [-LEARNER_E_LAMBDA] = "LEARNER_E_LAMBDA (lambda not in [0, 1])",
        [-LEARNER_E_GAMMA] = "LEARNER_E_GAMMA (gamma not in [0, 1])",
        [-LEARNER_E_SIGMA] = "LEARNER_E_SIGMA (a joint not sigma_min <= sigma_init <= sigma_max)",
        [-LEARNER_E_MU] = "LEARNER_E_MU (a joint's mu_max not > 0)",
        [-LEARNER_E_QUEUE] = "LEARNER_E_QUEUE (queue_len not in 1..RLARM_QUEUE_MAX)",
    };
    return lookup(t, (int)(sizeof t / sizeof t[0]), code);
}

const char *ctrl_status_name(int code)
{
    static const char *const t[] = {
        [-CTRL_OK] = "CTRL_OK",
        [-CTRL_E_LAYOUT] = "CTRL_E_LAYOUT (cmac_layout_init refused lo, width, q or size)",
        [-CTRL_E_HASHED] = "CTRL_E_HASHED (the hashed flag disagrees with the layout)",
        [-CTRL_E_FORMAT] = "CTRL_E_FORMAT (unknown format, or a mu table or scale missing)",
        [-CTRL_E_LIMITS] = "CTRL_E_LIMITS (a limit not finite, min > max, or a bound not > 0)",
        [-CTRL_E_LEARN] = "CTRL_E_LEARN (learning needs all tables, or bad parameters)",
        [-CTRL_E_CRC] = "CTRL_E_CRC (the arrays' CRC-32 is not the descriptor's: corrupted)",
    };
    return lookup(t, (int)(sizeof t / sizeof t[0]), code);
}
