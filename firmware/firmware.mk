# firmware.mk - the flash-ready controller: export, Cortex-M4F and RISC-V builds,
# processor-in-the-loop test and benchmark. Included by the top-level Makefile.
#
#   make export          tables (runs/last/tables.bin, or EXPORT_TABLES=...) -> C headers
#   make firmware        MPS2 AN386 images (float32 and int16 tables): ELF, .bin, map, sizes
#   make firmware-riscv  the same sources for RV32IMAFC (compile and link only)
#   make pil             closed loop: firmware under qemu-system-arm, arm on the host
#   make bench-fw        instructions per step, flash, RAM, stack against the targets
#   make tablesize       Case 2 in 20736/16384/8192/4096 cells: success against flash
#   make check-fw        (part of make check) export round trip, layout mismatch,
#                        safe output, no hosted symbols, PIL agreement
#
# Layers: FW_CORE_SRC (freestanding core + ctrl, no board) and FW_PORT_SRC
# (firmware/port/mps2-an386: startup, vectors, UART, semihosting, PIL loop). Only
# the port sees the board; only the port links the target's C library.

FW          := $(BUILD)/fw
ARM_PREFIX  ?= arm-none-eabi-
ARM_CC      := $(ARM_PREFIX)gcc
ARM_SIZE    := $(ARM_PREFIX)size
ARM_NM      := $(ARM_PREFIX)nm
ARM_OBJCOPY := $(ARM_PREFIX)objcopy
RV_CC       ?= riscv64-unknown-elf-gcc
QEMU_ARM    ?= qemu-system-arm
ARM_ARCH    := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
RV_ARCH     := -march=rv32imafc -mabi=ilp32f -mcmodel=medany
FW_OPT      ?= -O2
# The strict list of the core, plus freestanding code generation. -ffp-contract=off
# as on the host: a fused multiply-add would break bit equality with the host.
FW_CFLAGS    = $(CORE_WARN) $(FPFLAGS) $(FW_OPT) -g -ffreestanding -fno-common \
               -ffunction-sections -fdata-sections -Iinclude
FW_PORT      := firmware/port/mps2-an386
FW_CORE_SRC  := firmware/core/agent.c firmware/core/cmac.c firmware/core/learner.c firmware/core/prng.c \
                firmware/core/reward.c firmware/ctrl/ctrl.c firmware/ctrl/super.c
FW_PORT_SRC  := $(FW_PORT)/startup.c $(FW_PORT)/semihost.c $(FW_PORT)/uart.c $(FW_PORT)/pil_main.c
RV_PORT      := firmware/port/riscv-virt

# What gets exported: the tables of the last `make train`, the mu tables only
# (EXPORT_FUNCS=mu,v adds V for monitoring; the learn image takes all five).
EXPORT_TABLES ?= runs/last/tables.bin
EXPORT_FUNCS  ?= mu
EXPORT        := $(PYTHON) tools/rlarm_export.py

# Firmware variants: NAME -> export options and extra compile flags.
FW_VARIANTS     := f32 i16
FW_EXPORT_f32   := --format f32 --functions $(EXPORT_FUNCS)
FW_EXPORT_i16   := --format i16 --functions $(EXPORT_FUNCS)
FW_EXPORT_learn := --format f32 --functions all
FW_DEFS_learn   := -DRLARM_CTRL_LEARN=1

.PHONY: export firmware firmware-learn firmware-riscv pil bench-fw check-fw check-xtarget tablesize \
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
# fw_image NAME, DIR, EXTRA_DEFS: DIR/rlarm_fw.{elf,bin,map}; every object keeps its
# -fstack-usage (.su) and call graph (.ci) beside it for the stack bound.
define fw_image_rule
$(2)/obj/%.o: %.c $(2)/rlarm_tables_gen.h firmware/firmware.mk | deps-firmware
	@mkdir -p $$(dir $$@)
	$(ARM_CC) $(ARM_ARCH) $(FW_CFLAGS) $(3) -I$(2) -I$(FW_PORT) -fstack-usage \
	    -fcallgraph-info=su -c $$< -o $$@
$(2)/rlarm_fw.elf: $(call obj,$(2)/obj,$(FW_CORE_SRC) $(FW_PORT_SRC)) $(FW_PORT)/link.ld
	$(ARM_CC) $(ARM_ARCH) -nostartfiles -T $(FW_PORT)/link.ld -Wl,--gc-sections \
	    -Wl,-Map=$(2)/rlarm_fw.map -Wl,--print-memory-usage $$(filter %.o,$$^) -lm -lc -lgcc -o $$@
	$(ARM_OBJCOPY) -O binary $$@ $(2)/rlarm_fw.bin
endef
$(foreach v,$(FW_VARIANTS) learn,$(eval $(call fw_image_rule,$(v),$(FW)/$(v),$(FW_DEFS_$(v)))))

FW_ELFS := $(foreach v,$(FW_VARIANTS),$(FW)/$(v)/rlarm_fw.elf)

firmware: $(FW_ELFS)
	@for v in $(FW_VARIANTS); do \
	    echo "== $(FW)/$$v/rlarm_fw.elf (tables $$v, $(EXPORT_FUNCS))"; \
	    $(ARM_SIZE) -A $(FW)/$$v/rlarm_fw.elf | awk '$$1 ~ /^\.(text|ARM.exidx|data|bss|stack)$$/'; \
	    $(PYTHON) tools/fw_report.py size $(FW)/$$v; \
	    $(PYTHON) tools/fw_report.py stack $(FW)/$$v ctrl_step; \
	done

# The on-line learning image: all five functions in float, a RAM copy of them.
firmware-learn: $(FW)/learn/rlarm_fw.elf
	$(ARM_SIZE) -A $< | awk '$$1 ~ /^\.(text|data|bss|stack)$$/'
	$(PYTHON) tools/fw_report.py size $(FW)/learn
	$(PYTHON) tools/fw_report.py stack $(FW)/learn ctrl_learn_step

# ---- RISC-V: the same freestanding sources, compile and link only ----------------
$(FW)/rv/obj/%.o: %.c $(FW)/f32/rlarm_tables_gen.h firmware/firmware.mk | deps-firmware
	@mkdir -p $(dir $@)
	$(RV_CC) $(RV_ARCH) $(FW_CFLAGS) -I$(FW)/f32 -isystem $(RV_PORT)/include -c $< -o $@
$(FW)/rv/obj/start.o: $(RV_PORT)/start.S | deps-firmware
	@mkdir -p $(dir $@)
	$(RV_CC) $(RV_ARCH) -c $< -o $@
# Every core source compiles; the greedy controller (ctrl, cmac) links, with no
# C library at all (the port's math.h maps the few libm calls to builtins).
$(FW)/rv/rlarm_fw_rv32.elf: $(FW)/rv/obj/start.o $(call obj,$(FW)/rv/obj,$(FW_CORE_SRC) $(RV_PORT)/main.c) $(RV_PORT)/link.ld
	$(RV_CC) $(RV_ARCH) -nostdlib -T $(RV_PORT)/link.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
	    -Wl,-Map=$(FW)/rv/rlarm_fw_rv32.map $(FW)/rv/obj/start.o \
	    $(call obj,$(FW)/rv/obj,firmware/ctrl/ctrl.c firmware/ctrl/super.c firmware/core/cmac.c $(RV_PORT)/main.c) -lgcc -o $@
firmware-riscv: $(FW)/rv/rlarm_fw_rv32.elf
	$(RV_CC:gcc=size) $<

# ---- processor in the loop ------------------------------------------------------
PIL_ARGS ?=
pil: $(BUILD)/rlarm $(FW_ELFS)
	@if ! command -v $(QEMU_ARM) >/dev/null 2>&1; then \
	    echo "pil: SKIPPED: $(QEMU_ARM) not found (sh tools/deps.sh pil installs it)"; exit 0; fi; \
	for v in $(FW_VARIANTS); do \
	    ./$(BUILD)/rlarm pil --tables $(EXPORT_TABLES) --format $$v \
	        --firmware $(FW)/$$v/rlarm_fw.elf --qemu $(QEMU_ARM) $(PIL_ARGS) || exit 1; \
	done

# ---- benchmark --------------------------------------------------------------------
# Instructions per step: qemu runs the f32 image with one guest instruction per
# translation block and logs every block it executes (-singlestep -d exec,nochain);
# tools/fw_report.py counts the logged instructions between the bench_begin and
# bench_end markers around each ctrl_step call (exact, not sampled).
BENCH_STEPS ?= 200
BENCH_EXTRA += bench-fw
bench-fw: $(FW_ELFS) | deps-pil
	@for v in $(FW_VARIANTS); do \
	    $(PYTHON) tools/fw_report.py bench $(FW)/$$v --qemu $(QEMU_ARM) --steps $(BENCH_STEPS) \
	        --format $$v || exit 1; \
	done

# ---- table-size study -------------------------------------------------------------
# Case 2 trained into 20736 (direct), 16384, 8192 and 4096 cells; the greedy
# evaluation of float and int16 tables (host, the controller's code) and the flash
# bytes of the mu tables of each. TS_CYCLES=200 is the paper's length.
TS_CYCLES ?= 200
TS_SIZES  ?= direct 16384 8192 4096 2048 1024 512
TS_DIR    := runs/tablesize
tablesize: $(BUILD)/rlarm
	@mkdir -p $(TS_DIR)
	@echo "size_cells,flash_bytes,format,successes,collisions,timeouts,starts" > $(TS_DIR)/tablesize.csv.tmp
	@set -e; for s in $(TS_SIZES); do \
	    d=$(TS_DIR)/size$$s; \
	    opt=$$( [ $$s = direct ] || echo "--size $$s" ); \
	    ./$(BUILD)/rlarm train --preset case2 --seed $(SEED) --cycles $(TS_CYCLES) $$opt \
	        --out $$d --force > $$d.train.log 2>&1 || { cat $$d.train.log; exit 1; }; \
	    for f in f32 i16; do \
	        ./$(BUILD)/rlarm pil --tables $$d/tables.bin --format $$f --csv >> $(TS_DIR)/tablesize.csv.tmp; \
	    done; \
	done
	@mv $(TS_DIR)/tablesize.csv.tmp $(TS_DIR)/tablesize.csv
	@column -s, -t $(TS_DIR)/tablesize.csv

# ---- tests (make check) -------------------------------------------------------------
# Small, quickly trained tables so that check does not depend on runs/: direct
# Case 2 and a hashed 4096-cell table (collisions really happen).
CK        := $(FW)/ck
CK_CYCLES ?= 10
$(CK)/direct/tables.bin: $(BUILD)/rlarm
	@mkdir -p $(dir $@)
	./$(BUILD)/rlarm train --preset case2 --cycles $(CK_CYCLES) --out $(dir $@) --force >/dev/null
$(CK)/hashed/tables.bin: $(BUILD)/rlarm
	@mkdir -p $(dir $@)
	./$(BUILD)/rlarm train --preset case2 --cycles $(CK_CYCLES) --size 4096 --out $(dir $@) --force >/dev/null

CHECK_EXTRA += check-fw
check-fw: $(BUILD)/rlarm $(CK)/direct/tables.bin $(CK)/hashed/tables.bin | deps-firmware deps-pil
	$(PYTHON) tools/fw_check.py --build $(FW) --rlarm ./$(BUILD)/rlarm --qemu $(QEMU_ARM) \
	    --make "$(MAKE)" $(CK)/direct/tables.bin $(CK)/hashed/tables.bin

# ---- cross-target determinism ------------------------------------------------------
# The same probe of the core's arithmetic (PCG32, Gaussian, logarithm, CMAC tiles,
# learner updates; tests/fw/xtarget.c) built for the host and for the Cortex-M4F
# and run under qemu: the two outputs must be equal byte for byte. (qemu writes the
# semihosting console to its standard error when that is not a terminal.)
XT       := $(FW)/xtarget
XT_CORE  := tests/fw/xtarget.c firmware/core/cmac.c firmware/core/learner.c \
            firmware/core/prng.c
XT_PORT  := $(FW_PORT)/startup.c $(FW_PORT)/semihost.c tests/fw/xtarget_main.c
$(XT)/xtarget_host: $(XT_CORE) tests/fw/xtarget_host.c tests/fw/xtarget.h firmware/firmware.mk
	@mkdir -p $(dir $@)
	$(CC) $(CORE_WARN) $(FPFLAGS) $(OPT) -Iinclude -Itests/fw $(filter %.c,$^) -o $@ -lm
$(XT)/obj/%.o: %.c tests/fw/xtarget.h firmware/firmware.mk | deps-firmware
	@mkdir -p $(dir $@)
	$(ARM_CC) $(ARM_ARCH) $(FW_CFLAGS) -Itests/fw -I$(FW_PORT) -c $< -o $@
$(XT)/xtarget.elf: $(call obj,$(XT)/obj,$(XT_CORE) $(XT_PORT)) $(FW_PORT)/link.ld
	$(ARM_CC) $(ARM_ARCH) -nostartfiles -T $(FW_PORT)/link.ld -Wl,--gc-sections \
	    $(filter %.o,$^) -lm -lc -lgcc -o $@
CHECK_EXTRA += check-xtarget
check-xtarget: $(XT)/xtarget_host $(XT)/xtarget.elf | deps-pil
	@if ! command -v $(QEMU_ARM) >/dev/null 2>&1; then \
	    echo "check-xtarget: SKIPPED: $(QEMU_ARM) not found (sh tools/deps.sh pil)"; exit 0; fi; \
	./$(XT)/xtarget_host > $(XT)/host.txt && \
	timeout 60 $(QEMU_ARM) -M mps2-an386 -nographic -monitor none \
	    -semihosting-config enable=on,target=native -kernel $(XT)/xtarget.elf \
	    < /dev/null > /dev/null 2> $(XT)/mcu.txt && \
	if cmp -s $(XT)/host.txt $(XT)/mcu.txt; then \
	    echo "check-xtarget: host and Cortex-M4F agree on all $$(wc -l < $(XT)/host.txt) lines"; \
	else echo "check-xtarget: host and Cortex-M4F differ:"; diff $(XT)/host.txt $(XT)/mcu.txt; exit 1; fi
