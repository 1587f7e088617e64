# rlarm - reinforcement-learning torque control of a two-link arm (Tham & Prager 1992).
#
# Layers, as the tree shows them:
#   CORE     firmware/core/   freestanding C99: CMAC, learner, reward, PRNG
#   CTRL     firmware/ctrl/   freestanding control loop for the MCU
#   TRAINER  trainer/         hosted, in four layers; a file includes its own layer and
#                             those below it only (tools/check_layers.sh):
#     SIM    trainer/sim/     arm dynamics, RK4, trig, collisions, scenario model, C-space
#     LEARN  trainer/learn/   training loop, evaluation (uses sim and the core)
#     IO     trainer/io/      tables and checkpoint file, scenario file, CSV, CRC-32, PIL link
#     APP    trainer/app/     main, one file per subcommand, options, progress: the only
#                             layer that prints to the terminal or exits
#   TESTS    tests/           Check unit tests of all of the above
#   TOOLS    tools/           numpy analysis, export, gnuplot figures
#
# Main targets: train check bench firmware pil export figures fuzz clean.

CC       ?= gcc
CASE     ?= case2
SEED     ?= 1
OUT      ?= runs/$(CASE)-s$(SEED)
BUILD    := build
# The first python3 that imports numpy; else Debian's, which tools/deps.sh gives numpy
# before any target runs Python (the python3 first on PATH may be another one).
PYTHON   := $(or $(shell for p in /usr/bin/python3 python3; do $$p -c 'import numpy' >/dev/null 2>&1 && { echo $$p; break; }; done),/usr/bin/python3)
DEPS     := sh tools/deps.sh

# Bit-identical float arithmetic on every target: no fused multiply-add, no
# fast-math. Warnings are errors everywhere; the freestanding code gets the
# strictest list.
FPFLAGS  := -ffp-contract=off -fno-fast-math
WARN     := -std=c99 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wundef \
            -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wdouble-promotion
CORE_WARN := $(WARN) -Wconversion -Wfloat-conversion
# Check's float assertions are variadic (they promote), and suites are declared by the runner.
TEST_WARN := -Wno-double-promotion -Wno-missing-prototypes
OPT      ?= -O2
CFLAGS   ?= $(OPT) -g
# Firmware objects see the public headers only; the trainer's layers include each
# other as "sim/arm.h", "io/tables.h", ...
FW_INC   := -Iinclude
INC      := -Iinclude -Itrainer
# The host builds the controller with on-line learning (one struct layout for every
# host object); the MCU images choose per image (firmware/firmware.mk).
HOST_CFLAGS = $(CFLAGS) $(FPFLAGS) -DRLARM_CTRL_LEARN=1 -D_POSIX_C_SOURCE=200809L -MMD -MP
# build/rlarm is linked with link-time optimization: the core's small functions (agent,
# learner, CMAC, PRNG, reward) inline into the trial loop across files (measured:
# about 2% of the training loop's CPU time). Fat objects, so that the tests link the
# same objects without it. Same floating-point operations (FPFLAGS at the link too).
HOST_LTO := -flto=auto -ffat-lto-objects

CORE_SRC    := $(wildcard firmware/core/*.c)
CTRL_SRC    := $(wildcard firmware/ctrl/*.c)
# The arm: arm.c + arm2.c (two links, fast) in the 2-joint build; arm_n.c (n links
# through nlink.c) in builds with more joints.
SIM_N_SRC   := trainer/sim/arm_n.c
SIM_2_SRC   := trainer/sim/arm.c trainer/sim/arm2.c
SIM_SRC     := $(filter-out $(SIM_N_SRC),$(wildcard trainer/sim/*.c))
LEARN_SRC   := $(wildcard trainer/learn/*.c)
IO_SRC      := $(wildcard trainer/io/*.c)
APP_SRC     := $(filter-out trainer/app/main.c,$(wildcard trainer/app/*.c))
TRAINER_SRC := $(SIM_SRC) $(LEARN_SRC) $(IO_SRC) $(APP_SRC)
TEST_SRC    := $(wildcard tests/check_*.c)

# obj DIR, SOURCES -> object paths under DIR
obj = $(patsubst %.c,$(1)/%.o,$(2))

CORE_O    := $(call obj,$(BUILD)/host,$(CORE_SRC) $(CTRL_SRC))
SIM_O     := $(call obj,$(BUILD)/host,$(SIM_SRC))
LEARN_O   := $(call obj,$(BUILD)/host,$(LEARN_SRC))
IO_O      := $(call obj,$(BUILD)/host,$(IO_SRC))
APP_O     := $(call obj,$(BUILD)/host,$(APP_SRC))
TRAINER_O := $(SIM_O) $(LEARN_O) $(IO_O) $(APP_O)
MAIN_O    := $(call obj,$(BUILD)/host,trainer/app/main.c)
# The simulator is numerical code like the core: the core's strict list.
trainer_warn = $(if $(filter trainer/sim/%,$(1)),$(CORE_WARN),$(WARN))
TEST_O    := $(call obj,$(BUILD)/host,$(TEST_SRC) tests/run_tests.c)

.PHONY: all train check check-unit check-layers check-3link check-goal check-pin bench bench-host bench-lean clean deps-build deps-check
all: $(BUILD)/rlarm

deps-build:
	@$(DEPS) build
deps-check:
	@$(DEPS) check

$(BUILD)/host/firmware/%.o: firmware/%.c Makefile | deps-build
	@mkdir -p $(dir $@)
	$(CC) $(CORE_WARN) $(HOST_CFLAGS) $(HOST_LTO) $(FW_INC) -c $< -o $@

$(BUILD)/host/trainer/%.o: trainer/%.c Makefile | deps-build
	@mkdir -p $(dir $@)
	$(CC) $(call trainer_warn,$<) $(HOST_CFLAGS) $(HOST_LTO) $(INC) -c $< -o $@

$(BUILD)/host/tests/%.o: tests/%.c Makefile $(BUILD)/suites.inc | deps-check
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(TEST_WARN) $(HOST_CFLAGS) $(INC) -I$(BUILD) $$(pkg-config --cflags check) -c $< -o $@

$(BUILD)/rlarm: $(MAIN_O) $(TRAINER_O) $(CORE_O)
	$(CC) $(CFLAGS) $(FPFLAGS) $(HOST_LTO) $^ -o $@ -lm

# The test runner calls <name>_suite() for every tests/check_<name>.c.
$(BUILD)/suites.inc: $(TEST_SRC) Makefile
	@mkdir -p $(dir $@)
	@for f in $(TEST_SRC); do n=$${f#tests/check_}; echo "SUITE($${n%.c})"; done > $@.tmp && mv $@.tmp $@

$(BUILD)/run_tests: $(TEST_O) $(TRAINER_O) $(CORE_O)
	$(CC) $(CFLAGS) $^ -o $@ $$(pkg-config --libs check) -lm

# ---- the three-link trainer: the same sources with RLARM_JOINTS=3 ---------------
# build/rlarm3 trains, evaluates and exports the three-link arm (preset case2-3link);
# its hashed tables need a larger capacity than the 2-joint build's.
# The sensor supervisor's limits (rlarm_super.h) are the two-link arm's: off for three.
J3_DEFS   := -DRLARM_JOINTS=3 -DRLARM_CMAC_CAPACITY=262144u -DRLARM_CTRL_SUPER=0
J3_SRC    := $(CORE_SRC) $(CTRL_SRC) $(filter-out $(SIM_2_SRC),$(wildcard trainer/sim/*.c)) \
             $(SIM_N_SRC) $(LEARN_SRC) $(IO_SRC) $(APP_SRC)
J3_O      := $(call obj,$(BUILD)/host3,$(J3_SRC))
J3_MAIN_O := $(call obj,$(BUILD)/host3,trainer/app/main.c)

# host_variant DIR DEFS: the objects of a trainer built again with other core sizes,
# in $(BUILD)/DIR, as build/rlarm's (link-time optimization included).
define host_variant
$(BUILD)/$(1)/firmware/%.o: firmware/%.c Makefile | deps-build
	@mkdir -p $$(dir $$@)
	$$(CC) $$(CORE_WARN) $$(HOST_CFLAGS) $$(HOST_LTO) $(2) $$(FW_INC) -c $$< -o $$@

$(BUILD)/$(1)/trainer/%.o: trainer/%.c Makefile | deps-build
	@mkdir -p $$(dir $$@)
	$$(CC) $$(call trainer_warn,$$<) $$(HOST_CFLAGS) $$(HOST_LTO) $(2) $$(INC) -c $$< -o $$@
endef

$(eval $(call host_variant,host3,$(J3_DEFS)))
$(BUILD)/rlarm3: $(J3_MAIN_O) $(J3_O)
	$(CC) $(CFLAGS) $(FPFLAGS) $(HOST_LTO) $^ -o $@ -lm

# ---- the goal-conditioned trainer: the destination as two more CMAC inputs -------
# build/rlarm-goal (preset goal, Section 9.2) is the two-link arm with
# RLARM_GOAL_INPUTS = 2: the CMAC input is the joint state and the destination
# (rlarm_goal.h); its 6-D tiles are hashed into 2^18 cells by default. The sensor
# supervisor (rlarm_super.h) checks joint states only: off, as in build/rlarm3.
GOAL_DEFS   := -DRLARM_GOAL_INPUTS=2 -DRLARM_CMAC_CAPACITY=262144u -DRLARM_CTRL_SUPER=0
GOAL_SRC    := $(CORE_SRC) $(CTRL_SRC) $(SIM_SRC) $(LEARN_SRC) $(IO_SRC) $(APP_SRC)
GOAL_O      := $(call obj,$(BUILD)/hostg,$(GOAL_SRC))
GOAL_MAIN_O := $(call obj,$(BUILD)/hostg,trainer/app/main.c)

$(eval $(call host_variant,hostg,$(GOAL_DEFS)))
$(BUILD)/rlarm-goal: $(GOAL_MAIN_O) $(GOAL_O)
	$(CC) $(CFLAGS) $(FPFLAGS) $(HOST_LTO) $^ -o $@ -lm

# ---- train: the quick start's main job --------------------------------------
# Replaces the run in $(OUT); runs/last points at the latest one. SCENARIO=FILE trains
# (and evaluates) another scenario, e.g. tools/scenarios/soft-arrival.txt.
TRAIN_FLAGS ?=
SCENARIO ?=
SCN_FLAG = $(if $(SCENARIO),--scenario $(SCENARIO))
# Presets named *-3link train with build/rlarm3, the preset goal with build/rlarm-goal.
RLARM_BIN = $(BUILD)/$(if $(filter %-3link,$(CASE)),rlarm3,$(if $(filter goal,$(CASE)),rlarm-goal,rlarm))
train: $(RLARM_BIN)
	./$(RLARM_BIN) train --preset $(CASE) --seed $(SEED) --out $(OUT) --force $(SCN_FLAG) $(TRAIN_FLAGS)
	@mkdir -p runs && ln -sfn $(abspath $(OUT)) runs/last
	./$(RLARM_BIN) eval --tables $(OUT)/tables.bin --out $(OUT) --summary $(SCN_FLAG)

# ---- check: every test ---------------------------------------------------------
CHECK_EXTRA :=
check-unit: $(BUILD)/run_tests $(BUILD)/rlarm
	CK_FORK=no ./$(BUILD)/run_tests

# No #include in trainer/ points from a lower layer to a higher one; only app/ prints.
check-layers:
	sh tools/check_layers.sh
CHECK_EXTRA += check-layers

BENCH_EXTRA :=
bench-host: $(BUILD)/rlarm
	./$(BUILD)/rlarm bench

# LEAN=path/to/lean_loop.c: the yardstick of issue 9, built with our flags and run
# alternately with `rlarm train` (tools/bench_lean.py: pairs, medians, the ratio).
LEAN ?=
LEAN_PAIRS ?= 5
ifneq ($(LEAN),)
BENCH_EXTRA += bench-lean
endif
$(BUILD)/lean_loop: $(LEAN) Makefile
	@[ -n "$(LEAN)" ] || { echo "bench-lean: give the yardstick: LEAN=path/to/lean_loop.c" >&2; exit 1; }
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(FPFLAGS) $(LEAN) -o $@ -lm
bench-lean: $(BUILD)/rlarm $(BUILD)/lean_loop
	$(PYTHON) tools/bench_lean.py --rlarm ./$(BUILD)/rlarm --lean ./$(BUILD)/lean_loop \
	    --pairs $(LEAN_PAIRS)

clean:
	rm -rf $(BUILD)

# The core for a 3-link arm: the same sources with RLARM_JOINTS=3.
$(BUILD)/three_link: tests/three_link/check_three_link.c $(CORE_SRC) Makefile | deps-check
	@mkdir -p $(dir $@)
	$(CC) $(CORE_WARN) $(TEST_WARN) $(CFLAGS) $(FPFLAGS) -Iinclude -DRLARM_JOINTS=3 \
	    tests/three_link/check_three_link.c $(CORE_SRC) -o $@ $$(pkg-config --cflags --libs check) -lm
# The three-link trainer's own tests (tests/three_link/check_arm3.c) on the
# objects of build/rlarm3.
$(BUILD)/three_link_arm: tests/three_link/check_arm3.c $(filter-out $(J3_MAIN_O),$(J3_O)) Makefile | deps-check
	$(CC) $(WARN) $(TEST_WARN) $(HOST_CFLAGS) $(J3_DEFS) $(INC) $$(pkg-config --cflags check) \
	    $(filter %.c %.o,$^) -o $@ $$(pkg-config --libs check) -lm
check-3link: $(BUILD)/three_link $(BUILD)/three_link_arm
	CK_FORK=no ./$(BUILD)/three_link
	CK_FORK=no ./$(BUILD)/three_link_arm
CHECK_EXTRA += check-3link

# The goal trainer's tests (tests/goal/check_goal_train.c) on the objects of
# build/rlarm-goal, and a resume that must give the tables of an unbroken run.
$(BUILD)/goal_train: tests/goal/check_goal_train.c $(GOAL_O) Makefile | deps-check
	$(CC) $(WARN) $(TEST_WARN) $(HOST_CFLAGS) $(GOAL_DEFS) $(INC) $$(pkg-config --cflags check) \
	    $(filter %.c %.o,$^) -o $@ $$(pkg-config --libs check) -lm
check-goal: $(BUILD)/goal_train $(BUILD)/rlarm-goal $(BUILD)/rlarm
	CK_FORK=no ./$(BUILD)/goal_train
	sh tests/goal/resume.sh ./$(BUILD)/rlarm-goal ./$(BUILD)/rlarm $(BUILD)/goal-resume
CHECK_EXTRA += check-goal

# The numbers of training, pinned: tables and log CRCs of three short runs
# (tests/pinned.txt). A change that moves them must update the pins and say why.
check-pin: $(BUILD)/rlarm
	$(PYTHON) tests/pin_check.py --rlarm ./$(BUILD)/rlarm
CHECK_EXTRA += check-pin

# Parts with their own make fragments (firmware, tools, robustness).
-include $(wildcard firmware/*.mk tools/*.mk tests/*.mk)

check: deps-check check-unit $(CHECK_EXTRA)
bench: bench-host $(BENCH_EXTRA)


-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
