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
FW_CORE_SRC  := firmware/core/agent.c firmware/core/cmac.c firmware/core/learner.c firmware/core/prng.c \
                firmware/core/reward.c firmware/ctrl/ctrl.c firmware/ctrl/super.c
FW_APP_SRC   := firmware/pil/pil.c
CM_PORT      := firmware/port/cortex-m
CM_SRC       := $(CM_PORT)/startup.c $(CM_PORT)/semihost.c $(CM_PORT)/cortex_m.c
RV_PORT      := firmware/port/riscv-virt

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
FW_VARIANTS     := f32 i16
FW_EXPORT_f32   := --format f32 --functions $(EXPORT_FUNCS)
FW_EXPORT_i16   := --format i16 --functions $(EXPORT_FUNCS)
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
$(1)/obj/%.o: %.c $(2)/rlarm_tables_gen.h firmware/firmware.mk | deps-firmware
	@mkdir -p $$(dir $$@)
	$(ARM_CC) $(ARM_ARCH) $(FW_CFLAGS) $(BOARD_DEFS_$(3)) $(4) -I$(2) -I$(CM_PORT) \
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

# ---- RISC-V: the same application on qemu virt, no C library at all ---------------
# Every core source compiles; the greedy controller (ctrl, cmac) and the PIL server
# link (the port's math.h maps the few libm calls to builtins).
RV_FLAGS := $(RV_ARCH) $(FW_CFLAGS) -isystem $(RV_PORT)/include -fstack-usage -fcallgraph-info=su
$(FW)/rv/obj/%.o: %.c $(FW)/f32/rlarm_tables_gen.h firmware/firmware.mk | deps-firmware
	@mkdir -p $(dir $@)
	$(RV_CC) $(RV_FLAGS) -I$(FW)/f32 -c $< -o $@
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
# Instructions per step: qemu runs each image with one guest instruction per
# translation block and logs every block it executes (-singlestep -d exec,nochain);
# tools/fw_report.py counts the logged instructions between the bench_begin and
# bench_end markers around each ctrl_step call (exact, not sampled). On the
# STM32F405 images it also estimates the part's cycles (168 MHz, 5 flash wait
# states: an estimate, qemu is not cycle-accurate); on RISC-V it reads minstret.
BENCH_STEPS ?= 200
BENCH_EXTRA += bench-fw
bench-fw: $(FW_ELFS) $(FW_STM32_ELFS) $(FW)/rv/rlarm_fw.elf | deps-pil
	@for v in $(FW_VARIANTS); do \
	    echo "== MPS2 AN386, $$v"; \
	    $(PYTHON) tools/fw_report.py bench $(FW)/$$v --qemu $(QEMU_ARM) --steps $(BENCH_STEPS) \
	        --format $$v || exit 1; \
	    echo "== STM32F405, $$v"; \
	    $(PYTHON) tools/fw_report.py bench $(FW)/stm32-$$v --qemu $(QEMU_ARM) --machine netduinoplus2 \
	        --header $(FW)/$$v --steps $(BENCH_STEPS) --format $$v || exit 1; \
	done; \
	echo "== RISC-V virt, f32"; \
	$(PYTHON) tools/fw_report.py bench $(FW)/rv --qemu $(QEMU_RV) --machine virt --header $(FW)/f32 \
	    --steps $(BENCH_STEPS) --format f32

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
	$(PYTHON) tools/fw_check.py --build $(FW) --rlarm ./$(BUILD)/rlarm --qemu $(QEMU_ARM) --qemu-rv $(QEMU_RV) \
	    --make "$(MAKE)" $(CK)/direct/tables.bin $(CK)/hashed/tables.bin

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
# learner updates; tests/fw/xtarget.c) built for the host, the Cortex-M4F (MPS2)
# and RV32IMAFC (virt) and run under qemu, printing on the board's UART: the
# outputs must be equal byte for byte.
XT       := $(FW)/xtarget
XT_CORE  := tests/fw/xtarget.c firmware/core/cmac.c firmware/core/learner.c \
            firmware/core/prng.c
XT_APP   := $(XT_CORE) firmware/ctrl/ctrl.c tests/fw/xtarget_main.c
$(XT)/xtarget_host: $(XT_CORE) tests/fw/xtarget_host.c tests/fw/xtarget.h firmware/firmware.mk
	@mkdir -p $(dir $@)
	$(CC) $(CORE_WARN) $(FPFLAGS) $(OPT) -Iinclude -Itests/fw $(filter %.c,$^) -o $@ -lm
$(XT)/obj/%.o: %.c tests/fw/xtarget.h firmware/firmware.mk | deps-firmware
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
