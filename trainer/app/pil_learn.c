/* pil_learn.c - `rlarm pil --learn N`: the on-line learning controller in closed
 * loop (see pil_learn.h). */
#include "app/pil_learn.h"

#include <stdio.h>
#include <string.h>

#include "app/cli.h"
#include "io/ctab.h"
#include "io/pil_link.h"
#include "learn/eval.h"
#include "learn/train.h"
#include "rlarm_agent.h"
#include "rlarm_ctrl.h"

/* The learner of the episodes: the host's ctrl_learn_step and, in PIL, the image's. */
typedef struct {
    const char *cmd;        /* for messages */
    ctrl_instance_t ctrl;   /* the host controller, learning */
    int pil;                /* 1 with the firmware in the loop */
    pil_link_t link;        /* the firmware under qemu */
    int trial;              /* current trial */
    long steps, faults;     /* learning steps, faulted ones (host) */
    long mismatches;        /* steps whose torques or flags differ (PIL) */
} learn_ctx_t;

void pil_mismatch_print(const char *cmd, const char *where, const uint32_t host[PIL_WORDS],
                        const uint32_t fw[PIL_WORDS])
{
    fprintf(stderr, "rlarm %s: %s: host", cmd, where);
    for (int k = 0; k < PIL_WORDS; k++)
        fprintf(stderr, " %08x", (unsigned)host[k]);
    fprintf(stderr, ", firmware");
    for (int k = 0; k < PIL_WORDS; k++)
        fprintf(stderr, " %08x", (unsigned)fw[k]);
    fprintf(stderr, " (torques, then flags)\n");
}

static int learn_step(void *vctx, const float *x, float r, int end, float *tau)
{
    learn_ctx_t *c = vctx;
    float t[RLARM_JOINTS];
    const uint32_t flags = ctrl_learn_step(&c->ctrl, x, r, end, t);
    c->steps++;
    c->faults += flags != 0u;
    if (c->pil) {
        char line[128];
        uint32_t tf[PIL_WORDS];
        const int rc = pil_link_learn(&c->link, x, r, end, tf, line, sizeof line);
        if (rc == -1)
            return cli_error(c->cmd, "firmware did not answer at trial %d", c->trial), 3;
        if (rc != 0)
            return cli_error(c->cmd, "firmware said '%s' at trial %d", line, c->trial), 3;
        uint32_t host[PIL_WORDS];
        for (int j = 0; j < RLARM_JOINTS; j++)
            host[j] = rlarm_f2u(t[j]);
        host[RLARM_JOINTS] = flags;
        if (memcmp(host, tf, sizeof tf) != 0) {
            if (c->mismatches < 5) {
                char where[32];
                snprintf(where, sizeof where, "trial %d", c->trial);
                pil_mismatch_print(c->cmd, where, host, tf);
            }
            c->mismatches++;
        }
    }
    if (end == AGENT_GO)
        for (int j = 0; j < RLARM_JOINTS; j++)
            tau[j] = t[j];
    return 0;
}

/* Check the image's banner against the tables: a learn image of these tables. */
static int check_banner(learn_ctx_t *c, const pil_learn_t *o)
{
    char line[256];
    uint32_t crc = 0;
    pil_banner_t bn;
    const int rc = pil_link_banner(&c->link, &bn, line, sizeof line);
    if (rc == -1)
        return cli_error(c->cmd, "%s: no banner from the firmware (is %s runnable?)", o->elf,
                         o->qemu);
    if (rc != 0 || !strstr(line, " learn=1"))
        return cli_error(c->cmd, "%s: not a learn image (banner '%s')", o->elf, line);
    if (pil_file_crc(o->tables, &crc) != 0 || bn.crc != crc ||
        bn.layout_id != pil_layout_id(&o->meta->layout, &o->meta->goal) || bn.format != CTRL_FMT_F32)
        return cli_error(c->cmd, "%s was built from other tables (banner '%s')", o->elf, line);
    return 0;
}

int pil_learn(const pil_learn_t *o)
{
    static learn_ctx_t c;
    static ctab_t start;
    static float ram[RLARM_CMAC_CAPACITY * RLARM_FUNCS];
    memset(&c, 0, sizeof c);
    c.cmd = o->cmd;
    /* The controller as the learn image builds it: every function in float32, the
     * default limits, the default constants with the torque bound as mu's. */
    ctab_build(&start, &o->meta->layout, o->w, o->meta->dt, CTRL_FMT_F32, CTAB_ALL);
    ctrl_limits_t lim;
    ctrl_limits_default(&lim);
    learner_params_t p;
    learner_default_params(&p);
    for (int j = 0; j < RLARM_JOINTS; j++)
        p.mu_max[j] = lim.torque_max;
    if (ctrl_init(&c.ctrl, &start.tab, &lim) != CTRL_OK ||
        ctrl_learn_init(&c.ctrl, &p, ram, CTRL_LEARN_SEED) != CTRL_OK)
        return cli_error(o->cmd, "%s: the controller refused the tables", o->tables);
    if (o->elf) {
        if (pil_link_start(&c.link, o->qemu, o->machine, o->elf) != 0)
            return cli_error(o->cmd, "cannot start %s", o->qemu), 1;
        c.pil = 1;
        if (check_banner(&c, o) != 0) {
            (void)pil_link_stop(&c.link);
            return 1;
        }
    }
    prng_t g;
    prng_seed(&g, o->seed, EVAL_PRNG_STREAM);
    train_stats_t all, block;
    memset(&all, 0, sizeof all);
    memset(&block, 0, sizeof block);
    int rc = 0;
    for (c.trial = 0; c.trial < o->trials && rc == 0; c.trial++) {
        arm_state_t s0;
        rl_event_kind_t end;
        trainer_random_start(o->scn, &g, &s0);
        rc = trainer_episode(o->scn, &o->meta->goal, arm_step, &s0, learn_step, &c, &block, &end);
        if (rc == 0 && (block.trials == (uint32_t)o->block || c.trial + 1 == o->trials)) {
            printf("pil learn: trials %d-%d: success %u, collision %u, timeout %u\n",
                   c.trial + 2 - (int)block.trials, c.trial + 1, (unsigned)block.successes,
                   (unsigned)(block.obstacle_hits + block.limit_hits), (unsigned)block.timeouts);
            all.successes += block.successes;
            memset(&block, 0, sizeof block);
        }
    }
    const uint32_t host_crc = ctrl_crc32(0, ram, sizeof(float) * cmac_weights(&o->meta->layout));
    printf("pil learn: %s, %u cells%s: host controller learnt on-line over %d trials, %ld steps "
           "(%ld faulted): success %u; weights crc %08x\n",
           o->tables, (unsigned)o->meta->layout.size, o->meta->layout.hashed ? " (hashed)" : "",
           c.trial, c.steps, c.faults, (unsigned)all.successes, (unsigned)host_crc);
    if (!c.pil)
        return rc;
    uint32_t fw_crc = 0;
    char line[128];
    const int wrc = rc == 0 ? pil_link_weights(&c.link, &fw_crc, line, sizeof line) : -1;
    const int exit_ok = pil_link_stop(&c.link);
    const int ok = rc == 0 && wrc == 0 && fw_crc == host_crc && c.mismatches == 0 && exit_ok;
    printf("pil learn: firmware %s under %s: torques and flags bit-equal at %ld/%ld steps, "
           "weights crc %08x (%s), qemu exit %s\n",
           o->elf, o->qemu, c.steps - c.mismatches, c.steps, (unsigned)fw_crc,
           wrc != 0 ? "no answer" : fw_crc == host_crc ? "equal" : "DIFFERENT",
           exit_ok ? "0" : "FAILED");
    printf("pil learn: %s\n", ok ? "PASS" : "FAIL");
    return rc ? rc : ok ? 0 : 1;
}
