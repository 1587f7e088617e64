# firmware.mk - the flash-ready controller: export, Cortex-M4F and RISC-V builds,
# processor-in-the-loop test and benchmark. Included by the top-level Makefile.
#
#   make export          tables (runs/last/tables.bin, or EXPORT_TABLES=...) -> C headers
#   make firmware        Cortex-M4F images (float32 and int16 tables) for two boards,
#                        MPS2 AN386 (build/fw/{f32,i16}) and STM32F405
#                        (build/fw/stm32-{f32,i16}): ELF, .bin, map, sizes
#   make firmware-riscv  the same application for RV32IMAFC, qemu virt (build/fw/rv)
#   make pil             closed loop: each image under qemu, the arm on the host
#   make bench-fw        instructions per step, flash, RAM, stack against the targets
#   make tablesize       Case 2 in 20736/16384/8192/4096 cells: success against flash
#   make learn-adapt     the learn image adapting on-line to a moved D under qemu
#   make check-fw        (part of make check) export round trip, CRC refusal, layout
#                        mismatch, no hosted symbols, PIL agreement on every board
#
# Layers: FW_CORE_SRC (freestanding core + ctrl, no board), FW_APP_SRC (the PIL
# server, firmware/pil: talks to a board through firmware/port/board.h) and a
# board's BOARD_SRC_* (firmware/port/<board>: startup, vectors, clocks, UART, the
# control loop; cortex-m/ is what the two Cortex-M4F boards share). Only a board
# sees its hardware; only a board links the target's C library (memcpy, memset).

FW          := $(BUILD)/fw
CK          := $(FW)/ck
ARM_PREFIX  ?= arm-none-eabi-
ARM_CC      := $(ARM_PREFIX)gcc
ARM_SIZE    := $(ARM_PREFIX)size
ARM_NM      := $(ARM_PREFIX)nm
ARM_OBJCOPY := $(ARM_PREFIX)objcopy
RV_CC       ?= riscv64-unknown-elf-gcc
QEMU_ARM    ?= qemu-system-arm
QEMU_RV     ?= qemu-system-riscv32
ARM_ARCH    := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
RV_ARCH     := -march=rv32imafc -mabi=ilp32f -mcmodel=medany
FW_OPT      ?= -O2
# The strict list of the core, plus freestanding code generation. -ffp-contract=off
# as on the host: a fused multiply-add would break bit equality with the host.
# -fno-math-errno: sqrtf is the FPU's instruction (correctly rounded, as the host's),
# not newlib's call, which sets errno and links __errno and its 1 KB impure_data.
FW_CFLAGS    = $(CORE_WARN) $(FPFLAGS) $(FW_OPT) -g -ffreestanding -fno-common \
               -fno-math-errno -ffunction-sections -fdata-sections -Iinclude -Ifirmware/port
# The images' controller takes the layout and format of their rlarm_tables_gen.h
# (on the include path) as compile-time constants; the host, and the probes that
# link ctrl.c without tables, keep the run-time path.
FW_FIXED     := -DRLARM_CTRL_FIXED=1
# The goal images' configuration (build/rlarm-goal's: two goal inputs, 2^18 capacity).
FWG_DEFS     := -DRLARM_GOAL_INPUTS=2 -DRLARM_CMAC_CAPACITY=262144u
FW_CORE_SRC  := firmware/core/agent.c firmware/core/cmac.c firmware/core/goal.c firmware/core/learner.c firmware/core/prng.c \
                firmware/core/reward.c firmware/ctrl/ctrl.c firmware/ctrl/super.c
FW_APP_SRC   := firmware/pil/pil.c firmware/pil/bench.c
CM_PORT      := firmware/port/cortex-m
CM_SRC       := $(CM_PORT)/startup.c $(CM_PORT)/semihost.c $(CM_PORT)/cortex_m.c
RV_PORT      := firmware/port/riscv-virt
# Every firmware object depends on the public headers and the ports' (the
# instance's layout, the config): a changed header rebuilds all of them.
FW_HDRS      := $(wildcard include/*.h firmware/pil/*.h firmware/port/*.h firmware/port/*/*.h \
                          $(RV_PORT)/include/*.h)

# Boards: port folder, sources, compile flags, qemu machine.
BOARD_DIR_mps2   := firmware/port/mps2-an386
BOARD_SRC_mps2   := $(CM_SRC) $(BOARD_DIR_mps2)/board.c
BOARD_DEFS_mps2  :=
BOARD_DIR_stm32  := firmware/port/stm32f405
BOARD_SRC_stm32  := $(CM_SRC) $(addprefix $(BOARD_DIR_stm32)/,clock.c control_loop.c board.c vectors.c)
# qemu's netduinoplus2 has no RCC and clocks its timers at 48 MHz (stm32f405/clock.h)
BOARD_DEFS_stm32 := -DSTM32F405_QEMU=1

# What gets exported: the tables of the last `make train`, the mu tables only
# (EXPORT_FUNCS=mu,v adds V for monitoring; the learn image takes all five).
EXPORT_TABLES ?= runs/last/tables.bin
EXPORT_FUNCS  ?= mu
EXPORT        := $(PYTHON) tools/rlarm_export.py

# Firmware variants: NAME -> export options and extra compile flags.
FW_VARIANTS     := f32 i16 i8
FW_EXPORT_f32   := --format f32 --functions $(EXPORT_FUNCS)
FW_EXPORT_i16   := --format i16 --functions $(EXPORT_FUNCS)
FW_EXPORT_i8    := --format i8 --functions $(EXPORT_FUNCS)
FW_EXPORT_learn := --format f32 --functions all
FW_DEFS_learn   := -DRLARM_CTRL_LEARN=1

.PHONY: export firmware firmware-learn firmware-riscv pil bench-fw check-fw check-fw-learn check-xtarget tablesize learn-adapt \
        deps-firmware deps-pil
deps-firmware:
	@$(DEPS) firmware
deps-pil:
	@$(DEPS) pil

# The default input: train first when it is missing.
runs/last/tables.bin:
	$(MAKE) train

# ---- export -----------------------------------------------------------------
# fw_export DIR, TABLES, OPTIONS: DIR/rlarm_tables_gen.h
define fw_export_rule
$(1)/rlarm_tables_gen.h: $(2) tools/rlarm_export.py tools/rlarm_tables.py
	@mkdir -p $(1)
	$(EXPORT) $(2) -o $$@ $(3)
endef
$(foreach v,$(FW_VARIANTS) learn,$(eval $(call fw_export_rule,$(FW)/$(v),$(EXPORT_TABLES),$(FW_EXPORT_$(v)))))

export: $(foreach v,$(FW_VARIANTS),$(FW)/$(v)/rlarm_tables_gen.h)

# ---- Cortex-M4F images ---------------------------------------------------------
# fw_image_rule DIR, HEADER_DIR, BOARD, EXTRA_DEFS: DIR/rlarm_fw.{elf,bin,map}; every
# object keeps its -fstack-usage (.su) and call graph (.ci) beside it for the stack bound.
define fw_image_rule
$(1)/obj/%.o: %.c $(2)/rlarm_tables_gen.h $(FW_HDRS) firmware/firmware.mk | deps-firmware
	@mkdir -p $$(dir $$@)
	$(ARM_CC) $(ARM_ARCH) $(FW_CFLAGS) $(FW_FIXED) $(BOARD_DEFS_$(3)) $(4) -I$(2) -I$(CM_PORT) \
	    -I$(BOARD_DIR_$(3)) -fstack-usage -fcallgraph-info=su -c $$< -o $$@
$(1)/rlarm_fw.elf: $(call obj,$(1)/obj,$(FW_CORE_SRC) $(FW_APP_SRC) $(BOARD_SRC_$(3))) \
                   $(BOARD_DIR_$(3))/link.ld $(CM_PORT)/sections.ld
	$(ARM_CC) $(ARM_ARCH) -nostartfiles -L$(CM_PORT) -T $(BOARD_DIR_$(3))/link.ld -Wl,--gc-sections \
	    -Wl,-Map=$(1)/rlarm_fw.map -Wl,--print-memory-usage $$(filter %.o,$$^) -lc -lgcc -o $$@
	$(ARM_OBJCOPY) -O binary $$@ $(1)/rlarm_fw.bin
endef
$(foreach v,$(FW_VARIANTS) learn,$(eval $(call fw_image_rule,$(FW)/$(v),$(FW)/$(v),mps2,$(FW_DEFS_$(v)))))
$(foreach v,$(FW_VARIANTS),$(eval $(call fw_image_rule,$(FW)/stm32-$(v),$(FW)/$(v),stm32,)))

FW_ELFS       := $(foreach v,$(FW_VARIANTS),$(FW)/$(v)/rlarm_fw.elf)
FW_STM32_ELFS := $(foreach v,$(FW_VARIANTS),$(FW)/stm32-$(v)/rlarm_fw.elf)

firmware: $(FW_ELFS) $(FW_STM32_ELFS)
	@for d in $(FW_VARIANTS) $(addprefix stm32-,$(FW_VARIANTS)); do \
	    echo "== $(FW)/$$d/rlarm_fw.elf (tables $${d#stm32-}, $(EXPORT_FUNCS))"; \
	    $(ARM_SIZE) -A $(FW)/$$d/rlarm_fw.elf | awk '$$1 ~ /^\.(text|ARM.exidx|data|bss|stack)$$/'; \
	    $(PYTHON) tools/fw_report.py size $(FW)/$$d; \
	    $(PYTHON) tools/fw_report.py stack $(FW)/$$d ctrl_step; \
	done

# The on-line learning image: all five functions in float, a RAM copy of them.
firmware-learn: $(FW)/learn/rlarm_fw.elf
	$(ARM_SIZE) -A $< | awk '$$1 ~ /^\.(text|data|bss|stack)$$/'
	$(PYTHON) tools/fw_report.py size $(FW)/learn
	$(PYTHON) tools/fw_report.py stack $(FW)/learn ctrl_learn_step

# ---- three links: the same sources with RLARM_JOINTS=3 ---------------------------
#   make firmware-3link  build/fw/{f32,i16}-3link/rlarm_fw.elf from EXPORT_TABLES3 (the
#                        three-link run of build/rlarm3; trained first if missing)
#   make pil-3link       each under qemu in closed loop with the three-link host arm
#   make bench-fw-3link  instructions/step, flash, RAM and stack of both
EXPORT_TABLES3 ?= runs/case2-3link-s1/tables.bin
FW3_VARIANTS   := f32-3link i16-3link
# The fixed-layout fast path is written for two joints: three use the run-time layout;
# the sensor supervisor's limits are the two-link arm's: off, as in build/rlarm3.
FW3_DEFS       := -DRLARM_JOINTS=3 -DRLARM_CMAC_CAPACITY=262144u -URLARM_CTRL_FIXED \
                  -DRLARM_CTRL_SUPER=0
FW_EXPORT_f32-3link := --format f32 --functions mu
FW_EXPORT_i16-3link := --format i16 --functions mu
$(foreach v,$(FW3_VARIANTS),$(eval $(call fw_export_rule,$(FW)/$(v),$(EXPORT_TABLES3),$(FW_EXPORT_$(v)))))
$(foreach v,$(FW3_VARIANTS),$(eval $(call fw_image_rule,$(FW)/$(v),$(FW)/$(v),mps2,$(FW3_DEFS))))
FW3_ELFS := $(foreach v,$(FW3_VARIANTS),$(FW)/$(v)/rlarm_fw.elf)

runs/case2-3link-s1/tables.bin:
	$(MAKE) train CASE=case2-3link SEED=1

.PHONY: firmware-3link pil-3link bench-fw-3link
firmware-3link: $(FW3_ELFS)
	@for v in $(FW3_VARIANTS); do \
	    echo "== $(FW)/$$v/rlarm_fw.elf (three links, tables $${v%-3link}, mu)"; \
	    $(ARM_SIZE) -A $(FW)/$$v/rlarm_fw.elf | awk '$$1 ~ /^\.(text|ARM.exidx|data|bss|stack)$$/'; \
	    $(PYTHON) tools/fw_report.py size $(FW)/$$v; \
	    $(PYTHON) tools/fw_report.py stack $(FW)/$$v ctrl_step; \
	done

pil-3link: $(BUILD)/rlarm3 $(FW3_ELFS)
	@if ! command -v $(QEMU_ARM) >/dev/null 2>&1; then \
	    echo "pil-3link: SKIPPED: $(QEMU_ARM) not found (sh tools/deps.sh pil installs it)"; exit 0; fi; \
	for v in $(FW3_VARIANTS); do \
	    ./$(BUILD)/rlarm3 pil --tables $(EXPORT_TABLES3) --format $${v%-3link} \
	        --firmware $(FW)/$$v/rlarm_fw.elf --qemu $(QEMU_ARM) $(PIL_ARGS) || exit 1; \
	done

# The two-link targets do not apply: the three-link bench images are measured only.
BENCH_DEFS_f32-3link := $(FW3_DEFS)
BENCH_DEFS_i16-3link := $(FW3_DEFS)
bench-fw-3link: $(FW3_ELFS) $(foreach v,$(FW3_VARIANTS),$(FW)/bench/m4/$(v)/bench.elf) | deps-pil
	@for v in $(FW3_VARIANTS); do \
	    $(PYTHON) tools/fw_report.py size $(FW)/$$v || exit 1; \
	    $(PYTHON) tools/fw_report.py bench $(FW)/bench/m4/$$v/bench.elf --qemu $(QEMU_ARM) \
	        --machine mps2-an386 --steps $(BENCH_STEPS) --label "m4 $$v" || exit 1; \
	done

# ---- RISC-V: the same application on qemu virt, no C library at all ---------------
# Every core source compiles; the greedy controller (ctrl, cmac) and the PIL server
# link (the port's math.h maps the few libm calls to builtins).
RV_FLAGS := $(RV_ARCH) $(FW_CFLAGS) -isystem $(RV_PORT)/include -fstack-usage -fcallgraph-info=su
$(FW)/rv/obj/%.o: %.c $(FW)/f32/rlarm_tables_gen.h $(FW_HDRS) firmware/firmware.mk | deps-firmware
	@mkdir -p $(dir $@)
	$(RV_CC) $(RV_FLAGS) $(FW_FIXED) -I$(FW)/f32 -c $< -o $@
$(FW)/rv/obj/start.o: $(RV_PORT)/start.S | deps-firmware
	@mkdir -p $(dir $@)
	$(RV_CC) $(RV_ARCH) -c $< -o $@
RV_LINK = $(RV_CC) $(RV_ARCH) -nostdlib -T $(RV_PORT)/link.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments
RV_APP  := firmware/ctrl/ctrl.c firmware/ctrl/super.c firmware/core/cmac.c $(RV_PORT)/board.c $(FW_APP_SRC)
$(FW)/rv/rlarm_fw.elf: $(FW)/rv/obj/start.o $(call obj,$(FW)/rv/obj,$(FW_CORE_SRC) $(RV_APP)) $(RV_PORT)/link.ld
	$(RV_LINK) -Wl,-Map=$(FW)/rv/rlarm_fw.map $(FW)/rv/obj/start.o $(call obj,$(FW)/rv/obj,$(RV_APP)) -lgcc -o $@
firmware-riscv: $(FW)/rv/rlarm_fw.elf
	$(RV_CC:gcc=size) $<

# ---- processor in the loop ------------------------------------------------------
# Every image in closed loop with the host arm; each must agree with the host bit
# for bit (rlarm pil --machine picks qemu's board).
PIL_ARGS ?=
pil: $(BUILD)/rlarm $(FW_ELFS) $(FW_STM32_ELFS) $(FW)/rv/rlarm_fw.elf
	@if ! command -v $(QEMU_ARM) >/dev/null 2>&1; then \
	    echo "pil: SKIPPED: $(QEMU_ARM) not found (sh tools/deps.sh pil installs it)"; exit 0; fi; \
	for v in $(FW_VARIANTS); do \
	    for b in mps2-an386:$(FW)/$$v netduinoplus2:$(FW)/stm32-$$v; do \
	        ./$(BUILD)/rlarm pil --tables $(EXPORT_TABLES) --format $$v --machine $${b%%:*} \
	            --firmware $${b#*:}/rlarm_fw.elf --qemu $(QEMU_ARM) $(PIL_ARGS) || exit 1; \
	    done; \
	done; \
	./$(BUILD)/rlarm pil --tables $(EXPORT_TABLES) --format f32 --machine virt \
	    --firmware $(FW)/rv/rlarm_fw.elf --qemu $(QEMU_RV) $(PIL_ARGS)

# ---- benchmark --------------------------------------------------------------------
# Instructions per greedy step, counted exactly: qemu runs a bench image
# (tests/fw/bench_main.c: BENCH_STEPS steps of firmware/pil/bench.c at pseudo-random
# states in the accepted box, then exit) with one guest instruction per translation
# block and logs every block it executes (-singlestep -d exec,nochain);
# tools/fw_report.py counts the logged instructions of each ctrl_step call between
# the bench_begin and bench_end markers. Images: the direct float32 and int16 tables
# of EXPORT_TABLES, and float32 and int16 tables hashed into 4,096 cells
# (BENCH_HASHED_TABLES, by default the 10-cycle tables of make check: the count does
# not depend on the weights), on Cortex-M4F at -O2 (the targets) and -Os, Cortex-M7
# (qemu mps2-an500) and a soft-float Cortex-M0 (qemu microbit). From the traced
# instructions of the Cortex-M4F -O2 images (the STM32F405 images' ctrl_step: same
# code, same flags) fw_report also ESTIMATES the STM32F405's cycles (168 MHz, 5
# flash wait states; qemu is not cycle-accurate). The RISC-V PIL image reads
# minstret around each step of its B command. The PIL images' flash, RAM and stack
# are checked against their budgets.
BENCH_STEPS ?= 200
BENCH_HASHED_TABLES ?= $(CK)/hashed/tables.bin
BENCH_VARIANTS := f32 i16 i8 hf32 hi16 hi8
# m4-super: the Cortex-M4F -O2 step with the sensor supervisor (on by default in
# the PIL images and in a user's build); the other images count the greedy step
# alone (-DRLARM_CTRL_SUPER=0), which the targets are for, so that the
# supervisor's cost shows as the difference.
BENCH_CPUS     := m4 m4-super m4-Os m7 m0
FW_EXPORT_hf32 := $(FW_EXPORT_f32)
FW_EXPORT_hi16 := $(FW_EXPORT_i16)
FW_EXPORT_hi8  := $(FW_EXPORT_i8)
$(foreach v,hf32 hi16 hi8,$(eval $(call fw_export_rule,$(FW)/$(v),$(BENCH_HASHED_TABLES),$(FW_EXPORT_$(v)))))
BENCH_ARCH_m4    := $(ARM_ARCH)
BENCH_ARCH_m4-super := $(ARM_ARCH)
BENCH_ARCH_m4-Os := $(ARM_ARCH) -Os
BENCH_ARCH_m7    := -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16
BENCH_ARCH_m0    := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
BENCH_QEMU_m4    := mps2-an386
BENCH_QEMU_m4-super := mps2-an386
BENCH_QEMU_m4-Os := mps2-an386
BENCH_QEMU_m7    := mps2-an500
BENCH_QEMU_m0    := microbit
BENCH_NAME_f32   := f32 direct
BENCH_NAME_i16   := i16 direct
BENCH_NAME_hf32  := f32 hashed 4096
BENCH_NAME_hi16  := i16 hashed 4096
BENCH_NAME_i8    := i8 direct
BENCH_NAME_hi8   := i8 hashed 4096
# The issue's targets and aims, Cortex-M4F at -O2 (instructions per step).
BENCH_GOAL_m4_f32  := --target 150 --aim 125
BENCH_GOAL_m4_i16  := --target 135 --aim 115
BENCH_GOAL_m4_hf32 := --target 200 --aim 160
BENCH_SRC := $(FW_CORE_SRC) $(CM_SRC) firmware/pil/bench.c \
             tests/fw/bench_main.c
# bench_rule CPU, VARIANT: $(FW)/bench/CPU/VARIANT/bench.elf (the arch flags come
# after FW_CFLAGS, so that -Os overrides its -O2)
define bench_rule
$(FW)/bench/$(1)/$(2)/obj/%.o: %.c $(FW)/$(2)/rlarm_tables_gen.h $(FW_HDRS) firmware/firmware.mk | deps-firmware
	@mkdir -p $$(dir $$@)
	$(ARM_CC) $(FW_CFLAGS) $(FW_FIXED) $(BENCH_ARCH_$(1)) $(if $(filter m4-super,$(1)),,-DRLARM_CTRL_SUPER=0) $(BENCH_DEFS_$(2)) \
	    -DBENCH_STEPS=$(BENCH_STEPS)u -I$(FW)/$(2) \
	    -I$(CM_PORT) -Ifirmware/pil -c $$< -o $$@
$(FW)/bench/$(1)/$(2)/bench.elf: $(call obj,$(FW)/bench/$(1)/$(2)/obj,$(BENCH_SRC)) $(BOARD_DIR_mps2)/link.ld
	$(ARM_CC) $(BENCH_ARCH_$(1)) -nostartfiles -L$(CM_PORT) -T $(BOARD_DIR_mps2)/link.ld -Wl,--gc-sections \
	    $$(filter %.o,$$^) -lm -lc -lgcc -o $$@
endef
$(foreach c,$(BENCH_CPUS),$(foreach v,$(BENCH_VARIANTS),$(eval $(call bench_rule,$(c),$(v)))))
# and the three-link ones (bench-fw-3link)
$(foreach v,$(FW3_VARIANTS),$(eval $(call bench_rule,m4,$(v))))
# and the goal ones: Cortex-M4F -O2, the goal tables of make check (2^16 cells, hashed;
# the count does not depend on the weights), the same step with the goal inputs
BENCHG_VARIANTS := hg-f32 hg-i16 hg-i8
BENCH_GOAL_TABLES ?= $(CK)/goal/tables.bin
$(foreach f,f32 i16 i8,$(eval FW_EXPORT_hg-$(f) := --format $(f) --functions mu)$(eval BENCH_DEFS_hg-$(f) := $(FWG_DEFS)))
$(foreach v,$(BENCHG_VARIANTS),$(eval $(call fw_export_rule,$(FW)/$(v),$(BENCH_GOAL_TABLES),$(FW_EXPORT_$(v)))))
$(foreach v,$(BENCHG_VARIANTS),$(eval $(call bench_rule,m4,$(v))))
$(foreach v,$(BENCHG_VARIANTS),$(eval $(call fw_image_rule,$(FW)/$(v),$(FW)/$(v),mps2,$(FWG_DEFS))))
BENCH_ELFS := $(foreach c,$(BENCH_CPUS),$(foreach v,$(BENCH_VARIANTS),$(FW)/bench/$(c)/$(v)/bench.elf)) \
              $(foreach v,$(BENCHG_VARIANTS),$(FW)/bench/m4/$(v)/bench.elf $(FW)/$(v)/rlarm_fw.elf)

BENCH_EXTRA += bench-fw
bench-fw: $(FW_ELFS) $(FW_STM32_ELFS) $(FW)/rv/rlarm_fw.elf $(BENCH_ELFS) | deps-pil
	@for v in $(FW_VARIANTS); do \
	    for d in $$v stm32-$$v; do \
	        $(PYTHON) tools/fw_report.py budget $(FW)/$$d --format $$v || exit 1; done; done
	@st=0; $(foreach c,$(BENCH_CPUS),$(foreach v,$(BENCH_VARIANTS),\
	    $(PYTHON) tools/fw_report.py bench $(FW)/bench/$(c)/$(v)/bench.elf --qemu $(QEMU_ARM) \
	        --machine $(BENCH_QEMU_$(c)) --steps $(BENCH_STEPS) --label "$(c) $(BENCH_NAME_$(v))" \
	        $(BENCH_GOAL_$(c)_$(v)) $(if $(filter m4,$(c)),--f405 $(FW)/$(v)/rlarm_tables_gen.h) \
	        || st=1;)) exit $$st
	$(PYTHON) tools/fw_report.py counter $(FW)/rv/rlarm_fw.elf --qemu $(QEMU_RV) --machine virt \
	    --steps $(BENCH_STEPS) --label "RISC-V virt f32 direct"
	@st=0; for v in $(BENCHG_VARIANTS); do \
	    $(PYTHON) tools/fw_report.py bench $(FW)/bench/m4/$$v/bench.elf --qemu $(QEMU_ARM) \
	        --machine mps2-an386 --steps $(BENCH_STEPS) --label "m4 goal $${v#hg-} hashed 65536" \
	        --f405 $(FW)/$$v/rlarm_tables_gen.h || st=1; \
	    $(PYTHON) tools/fw_report.py size $(FW)/$$v || st=1; \
	done; exit $$st

# ---- table-size study -------------------------------------------------------------
# Case 2 trained into 20736 (direct), 16384, 8192 and 4096 cells; the greedy
# evaluation of float, int16 and int8 tables (host, the controller's code) and the flash
# bytes of the mu tables of each. TS_CYCLES=200 is the paper's length.
#
# CASE=goal: the goal preset (build/rlarm-goal, TSG_CYCLES cycles) in each TSG_SIZES
# entry CELLS:Q, hashed into CELLS cells with Q elements per goal input over the
# preset's 0.96 m (--goal-q); each table evaluated by `rlarm-goal eval` (the goal set) as float,
# and as the controller's int16 and int8 values (tools/rlarm_export.py --dequantized:
# the exporter's integers times the scale); tools/tablesize.py makes each row: flash
# bytes of the mu tables, success over the reachable random (start, D) pairs and over
# the destination grid's. Trained tables of TSG_CYCLES cycles are kept (TSG_RETRAIN=1
# trains anew).
TS_CYCLES ?= 200
TS_SIZES  ?= direct 16384 8192 4096 2048 1024 512
TS_DIR    := runs/tablesize
TSG_SIZES ?= 16384:6 65536:6 262144:6 16384:4 65536:4 16384:3 65536:3
TSG_CYCLES ?= 1000
TSG_DIR   := runs/tablesize-goal
TSG_RETRAIN ?=
ifeq ($(CASE),goal)
tablesize: $(BUILD)/rlarm-goal
	@mkdir -p $(TSG_DIR)
	@$(PYTHON) tools/tablesize.py --header > $(TSG_DIR)/tablesize.csv.tmp
	@set -e; for c in $(TSG_SIZES); do \
	    s=$${c%%:*}; q=$${c#*:}; \
	    case $$c in *:*) ;; *) echo "tablesize: TSG_SIZES entry '$$c' is not CELLS:Q" >&2; exit 2;; esac; \
	    d=$(TSG_DIR)/size$$s-q$$q; \
	    if [ -n "$(TSG_RETRAIN)" ] || [ ! -f $$d/tables.bin ] || \
	       ! $(PYTHON) tools/rlarm_tables.py $$d/tables.bin | grep ", $(TSG_CYCLES) cycles$$" > /dev/null; then \
	        nice -n 5 ./$(BUILD)/rlarm-goal train --preset goal --seed $(SEED) --cycles $(TSG_CYCLES) \
	            --size $$s --goal-q $$q --out $$d --force > $$d.train.log 2>&1 || \
	            { cat $$d.train.log; exit 1; }; fi; \
	    for f in f32 i16 i8; do \
	        t=$$d/tables.bin; \
	        if [ $$f != f32 ]; then t=$$d/tables-$$f.bin; \
	            $(EXPORT) $$d/tables.bin -o $$d/rlarm_tables_$$f.h --format $$f --functions mu \
	                --dequantized $$t > /dev/null; fi; \
	        mkdir -p $$d/eval-$$f; \
	        ./$(BUILD)/rlarm-goal eval --tables $$t --out $$d/eval-$$f > $$d/eval-$$f.log 2>&1 || \
	            { cat $$d/eval-$$f.log; exit 1; }; \
	        $(PYTHON) tools/tablesize.py --eval $$d/eval-$$f/eval.csv --size $$s --format $$f \
	            --goal-q $$q >> $(TSG_DIR)/tablesize.csv.tmp; \
	    done; \
	done
	@mv $(TSG_DIR)/tablesize.csv.tmp $(TSG_DIR)/tablesize.csv
	@column -s, -t $(TSG_DIR)/tablesize.csv
else
tablesize: $(BUILD)/rlarm
	@mkdir -p $(TS_DIR)
	@echo "size_cells,flash_bytes,format,successes,collisions,timeouts,starts" > $(TS_DIR)/tablesize.csv.tmp
	@set -e; for s in $(TS_SIZES); do \
	    d=$(TS_DIR)/size$$s; \
	    opt=$$( [ $$s = direct ] || echo "--size $$s" ); \
	    ./$(BUILD)/rlarm train --preset case2 --seed $(SEED) --cycles $(TS_CYCLES) $$opt \
	        --out $$d --force > $$d.train.log 2>&1 || { cat $$d.train.log; exit 1; }; \
	    for f in f32 i16 i8; do \
	        ./$(BUILD)/rlarm pil --tables $$d/tables.bin --format $$f --csv >> $(TS_DIR)/tablesize.csv.tmp; \
	    done; \
	done
	@mv $(TS_DIR)/tablesize.csv.tmp $(TS_DIR)/tablesize.csv
	@column -s, -t $(TS_DIR)/tablesize.csv
endif

# ---- on-device adaptation -------------------------------------------------------------
# The learn image (all five functions in float, hashed into LA_SIZES cells) starts from
# Case 2 tables trained for the default D (seed SEED, 200 cycles) and learns on-line
# for LA_TRIALS trials while the host simulates the arm with D moved 8 cm
# (tools/scenarios/moved-dest.txt): successes per 100 trials from first to last, on
# the host and under qemu, bit-equal, and the image's flash and RAM.
LA_SIZES  ?= 2048 4096
LA_TRIALS ?= 1000
LA_DIR    := runs/adapt
learn-adapt: $(BUILD)/rlarm | deps-firmware deps-pil
	@set -e; for s in $(LA_SIZES); do \
	    d=$(LA_DIR)/size$$s; mkdir -p $$d; \
	    ./$(BUILD)/rlarm train --preset case2 --seed $(SEED) --cycles 200 --size $$s \
	        --out $$d --force > $$d/train.log 2>&1 || { cat $$d/train.log; exit 1; }; \
	    $(MAKE) --no-print-directory firmware-learn EXPORT_TABLES=$$d/tables.bin FW=$$d/fw \
	        > $$d/fw.log 2>&1 || { cat $$d/fw.log; exit 1; }; \
	    echo "== $$s cells: learn image $$(grep -E '^(flash|RAM)' $$d/fw.log | tr '\n' ';')"; \
	    ./$(BUILD)/rlarm pil --tables $$d/tables.bin --learn $(LA_TRIALS) \
	        --adapt tools/scenarios/moved-dest.txt --firmware $$d/fw/learn/rlarm_fw.elf \
	        --qemu $(QEMU_ARM); \
	done

# ---- tests (make check) -------------------------------------------------------------
# Small, quickly trained tables so that check does not depend on runs/: direct
# Case 2 and a hashed 4096-cell table (collisions really happen).
CK_CYCLES ?= 10
$(CK)/direct/tables.bin: $(BUILD)/rlarm
	@mkdir -p $(dir $@)
	./$(BUILD)/rlarm train --preset case2 --cycles $(CK_CYCLES) --out $(dir $@) --force >/dev/null
$(CK)/hashed/tables.bin: $(BUILD)/rlarm
	@mkdir -p $(dir $@)
	./$(BUILD)/rlarm train --preset case2 --cycles $(CK_CYCLES) --size 4096 --out $(dir $@) --force >/dev/null

CHECK_EXTRA += check-fw
check-fw: $(BUILD)/rlarm $(CK)/direct/tables.bin $(CK)/hashed/tables.bin $(CK)/goal/tables.bin | deps-firmware deps-pil
	$(PYTHON) tools/fw_check.py --build $(FW) --rlarm ./$(BUILD)/rlarm --qemu $(QEMU_ARM) --qemu-rv $(QEMU_RV) \
	    --make "$(MAKE)" --goal $(CK)/goal/tables.bin $(CK)/direct/tables.bin $(CK)/hashed/tables.bin

# ---- on-line learning in the loop ------------------------------------------------------
# The learn image of the hashed check tables under qemu, learning on-line over 30
# trials (about 900 steps) while the host simulates the arm: every torque and the
# final weights (CRC-32) must equal the host's ctrl_learn_step (`rlarm pil --learn`).
CK_LEARN := $(CK)/hashed/fw-learn
CHECK_EXTRA += check-fw-learn
check-fw-learn: $(BUILD)/rlarm $(CK)/hashed/tables.bin | deps-firmware deps-pil
	@$(MAKE) --no-print-directory firmware-learn EXPORT_TABLES=$(CK)/hashed/tables.bin \
	    FW=$(CK_LEARN) > $(CK_LEARN).log 2>&1 || { cat $(CK_LEARN).log; exit 1; }
	./$(BUILD)/rlarm pil --tables $(CK)/hashed/tables.bin --learn 30 \
	    --firmware $(CK_LEARN)/learn/rlarm_fw.elf --qemu $(QEMU_ARM)

# ---- cross-target determinism ------------------------------------------------------
# The same probe of the core's arithmetic (PCG32, Gaussian, logarithm, CMAC tiles,
# learner updates, the goal inputs' goal_sincosf and goal_tip; tests/fw/xtarget.c) built for the host, the Cortex-M4F (MPS2)
# and RV32IMAFC (virt) and run under qemu, printing on the board's UART: the
# outputs must be equal byte for byte.
XT       := $(FW)/xtarget
XT_CORE  := tests/fw/xtarget.c firmware/core/cmac.c firmware/core/learner.c \
            firmware/core/prng.c firmware/core/goal.c
XT_APP   := $(XT_CORE) firmware/ctrl/ctrl.c tests/fw/xtarget_main.c
$(XT)/xtarget_host: $(XT_CORE) tests/fw/xtarget_host.c tests/fw/xtarget.h firmware/firmware.mk
	@mkdir -p $(dir $@)
	$(CC) $(CORE_WARN) $(FPFLAGS) $(OPT) -Iinclude -Itests/fw $(filter %.c,$^) -o $@ -lm
$(XT)/obj/%.o: %.c tests/fw/xtarget.h $(FW_HDRS) firmware/firmware.mk | deps-firmware
	@mkdir -p $(dir $@)
	$(ARM_CC) $(ARM_ARCH) $(FW_CFLAGS) -Itests/fw -I$(CM_PORT) -c $< -o $@
$(XT)/xtarget.elf: $(call obj,$(XT)/obj,$(XT_APP) $(BOARD_SRC_mps2)) $(BOARD_DIR_mps2)/link.ld
	$(ARM_CC) $(ARM_ARCH) -nostartfiles -L$(CM_PORT) -T $(BOARD_DIR_mps2)/link.ld -Wl,--gc-sections \
	    $(filter %.o,$^) -lc -lgcc -o $@
$(XT)/rv/obj/%.o: %.c tests/fw/xtarget.h firmware/firmware.mk | deps-firmware
	@mkdir -p $(dir $@)
	$(RV_CC) $(RV_FLAGS) -Itests/fw -c $< -o $@
$(XT)/xtarget_rv32.elf: $(FW)/rv/obj/start.o $(call obj,$(XT)/rv/obj,$(XT_APP) $(RV_PORT)/board.c) $(RV_PORT)/link.ld
	$(RV_LINK) $(filter %.o,$^) -lgcc -o $@
CHECK_EXTRA += check-xtarget
check-xtarget: $(XT)/xtarget_host $(XT)/xtarget.elf $(XT)/xtarget_rv32.elf | deps-pil
	@./$(XT)/xtarget_host > $(XT)/host.txt
	@set -e; for t in "Cortex-M4F:$(QEMU_ARM) -M mps2-an386 -semihosting-config enable=on,target=native:$(XT)/xtarget.elf" \
	                  "RV32IMAFC:$(QEMU_RV) -M virt -bios none:$(XT)/xtarget_rv32.elf"; do \
	    name=$${t%%:*}; rest=$${t#*:}; q=$${rest%%:*}; elf=$${rest#*:}; \
	    timeout 60 $$q -display none -monitor none -serial stdio -kernel $$elf \
	        < /dev/null > $(XT)/mcu.txt 2> $(XT)/mcu.err || { echo "check-xtarget: $$name run failed"; cat $(XT)/mcu.err; exit 1; }; \
	    if cmp -s $(XT)/host.txt $(XT)/mcu.txt; then \
	        echo "check-xtarget: host and $$name agree on all $$(wc -l < $(XT)/host.txt) lines"; \
	    else echo "check-xtarget: host and $$name differ:"; diff $(XT)/host.txt $(XT)/mcu.txt; exit 1; fi; \
	done

# ---- the goal build's controller (RLARM_GOAL_INPUTS = 2) ----------------------------
# tests/goal/check_ctrl_goal.c on the core and the controller built as build/rlarm-goal
# builds them: ctrl_set_dest, the goal inputs inside ctrl_step against goal_inputs,
# bad sensors and destinations, ctrl_init's goal checks.
CTRL_GOAL_DEFS := -DRLARM_GOAL_INPUTS=2 -DRLARM_CMAC_CAPACITY=262144u -DRLARM_CTRL_LEARN=1
$(BUILD)/ctrl_goal: tests/goal/check_ctrl_goal.c $(CORE_SRC) $(CTRL_SRC) trainer/io/ctab.c $(FW_HDRS) \
                    firmware/firmware.mk | deps-check
	@mkdir -p $(dir $@)
	$(CC) $(CORE_WARN) $(TEST_WARN) $(CFLAGS) $(FPFLAGS) $(CTRL_GOAL_DEFS) -Iinclude -Itrainer \
	    $(filter %.c,$^) -o $@ $$(pkg-config --cflags --libs check) -lm
.PHONY: check-ctrl-goal
CHECK_EXTRA += check-ctrl-goal
check-ctrl-goal: $(BUILD)/ctrl_goal
	CK_FORK=no ./$(BUILD)/ctrl_goal

# ---- goal images: the destination as input (RLARM_GOAL_INPUTS = 2) -------------------
#   make firmware-goal   build/fw/goal-{f32,i16,i8}/rlarm_fw.elf (MPS2 AN386) from
#                        EXPORT_TABLES_GOAL (a run of build/rlarm-goal; trained first if
#                        missing): the mu tables, the goal geometry, ctrl_set_dest on "D"
#   make pil-goal        each under qemu in closed loop with build/rlarm-goal over the
#                        first PIL_GOAL_STARTS (start, D) pairs of the goal evaluation set
#   make check-fw-goal   (make check) both on 10-cycle goal tables of 2^16 cells: export,
#                        the three images, PIL bit-equal over PIL_GOAL_CHECK pairs each
EXPORT_TABLES_GOAL ?= runs/goal-s1/tables.bin
FWG_VARIANTS := goal-f32 goal-i16 goal-i8
PIL_GOAL_STARTS ?= 200
PIL_GOAL_CHECK  ?= 100
$(foreach f,f32 i16 i8,$(eval FW_EXPORT_goal-$(f) := --format $(f) --functions mu))
$(foreach v,$(FWG_VARIANTS),$(eval $(call fw_export_rule,$(FW)/$(v),$(EXPORT_TABLES_GOAL),$(FW_EXPORT_$(v)))))
$(foreach v,$(FWG_VARIANTS),$(eval $(call fw_image_rule,$(FW)/$(v),$(FW)/$(v),mps2,$(FWG_DEFS))))
FWG_ELFS := $(foreach v,$(FWG_VARIANTS),$(FW)/$(v)/rlarm_fw.elf)

runs/goal-s1/tables.bin:
	$(MAKE) train CASE=goal SEED=1

.PHONY: firmware-goal pil-goal check-fw-goal
firmware-goal: $(FWG_ELFS)
	@for v in $(FWG_VARIANTS); do \
	    echo "== $(FW)/$$v/rlarm_fw.elf (goal inputs, tables $${v#goal-}, mu)"; \
	    $(PYTHON) tools/fw_report.py size $(FW)/$$v; \
	    $(PYTHON) tools/fw_report.py stack $(FW)/$$v ctrl_step; \
	done

pil-goal: $(BUILD)/rlarm-goal $(FWG_ELFS)
	@if ! command -v $(QEMU_ARM) >/dev/null 2>&1; then \
	    echo "pil-goal: SKIPPED: $(QEMU_ARM) not found (sh tools/deps.sh pil installs it)"; exit 0; fi; \
	for v in $(FWG_VARIANTS); do \
	    ./$(BUILD)/rlarm-goal pil --tables $(EXPORT_TABLES_GOAL) --format $${v#goal-} \
	        --firmware $(FW)/$$v/rlarm_fw.elf --qemu $(QEMU_ARM) --starts $(PIL_GOAL_STARTS) $(PIL_ARGS) || exit 1; \
	done

$(CK)/goal/tables.bin: $(BUILD)/rlarm-goal
	@mkdir -p $(dir $@)
	./$(BUILD)/rlarm-goal train --preset goal --cycles $(CK_CYCLES) --size 65536 --out $(dir $@) --force >/dev/null

CHECK_EXTRA += check-fw-goal
check-fw-goal: $(BUILD)/rlarm-goal $(CK)/goal/tables.bin | deps-firmware deps-pil
	@$(MAKE) --no-print-directory firmware-goal EXPORT_TABLES_GOAL=$(CK)/goal/tables.bin \
	    FW=$(CK)/goal/fw > $(CK)/goal/fw.log 2>&1 || { cat $(CK)/goal/fw.log; exit 1; }
	@grep -E '^(==|flash)' $(CK)/goal/fw.log
	@$(MAKE) --no-print-directory pil-goal EXPORT_TABLES_GOAL=$(CK)/goal/tables.bin \
	    FW=$(CK)/goal/fw PIL_GOAL_STARTS=$(PIL_GOAL_CHECK)
