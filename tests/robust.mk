# robust.mk - robustness (issue 5); included by the top-level Makefile.
#
#   make check-asan         the unit tests built with ASan + UBSan into build/asan/ and run
#   make check-asan-builds  check-3link and check-goal the same way, in build/asan-builds/
#   make check-valgrind     valgrind on a short train, a resume, an eval and a refused file
#   make check-kill         tests/kill_resume.sh: SIGKILL at seeded moments + resume, and
#                           SIGINT + resume, against an uninterrupted run
#   make check-static       cppcheck and clang-tidy (the check set below), warnings as errors
#   make check-fuzz-corpus  the fuzz targets' regression corpus through their entry points,
#                           built with $(CC) (no libFuzzer) and the sanitizers
#   make fuzz               the libFuzzer targets, FUZZ_SECONDS (60) each; new crashes land
#                           in build/fuzz/crash-*: copy them to tests/fuzz/corpus/<target>/
#
# The first six are part of `make check`; CI also runs `make fuzz`.

.PHONY: check-asan check-asan-builds check-valgrind check-kill check-static check-fuzz-corpus fuzz deps-fuzz

CHECK_EXTRA += check-asan check-asan-builds check-valgrind check-kill check-static check-fuzz-corpus

SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
ASAN_DIR := $(BUILD)/asan
ASAN_LIB_O := $(call obj,$(ASAN_DIR),$(CORE_SRC) $(CTRL_SRC) $(TRAINER_SRC))
ASAN_TEST_O := $(call obj,$(ASAN_DIR),$(TEST_SRC) tests/run_tests.c)
ROBUST_MK := tests/robust.mk

deps-fuzz:
	@$(DEPS) fuzz

# The same warnings as the normal build (the core's stricter list included), plus
# the sanitizers; ASan's leak checker runs too (CK_FORK=no keeps one process).
$(ASAN_DIR)/firmware/%.o: firmware/%.c Makefile $(ROBUST_MK) | deps-check
	@mkdir -p $(dir $@)
	$(CC) $(CORE_WARN) $(SAN) $(HOST_CFLAGS) $(FW_INC) -c $< -o $@

$(ASAN_DIR)/trainer/%.o: trainer/%.c Makefile $(ROBUST_MK) | deps-check
	@mkdir -p $(dir $@)
	$(CC) $(call trainer_warn,$<) $(SAN) $(HOST_CFLAGS) $(INC) -c $< -o $@

$(ASAN_DIR)/tests/%.o: tests/%.c Makefile $(ROBUST_MK) $(BUILD)/suites.inc | deps-check
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(TEST_WARN) $(SAN) $(HOST_CFLAGS) $(INC) -I$(BUILD) $$(pkg-config --cflags check) -c $< -o $@

$(ASAN_DIR)/run_tests: $(ASAN_TEST_O) $(ASAN_LIB_O)
	$(CC) $(CFLAGS) $(SAN) $^ -o $@ $$(pkg-config --libs check) -lm

check-asan: $(ASAN_DIR)/run_tests
	$(ASAN_ENV) ./$(ASAN_DIR)/run_tests

# The three-link and goal builds' own tests (check-3link, check-goal: unit tests, a
# short training, a resume) with the same sanitizers, in a build folder of their own.
ASAN_ENV := CK_FORK=no ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
            UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
check-asan-builds: | deps-check
	$(ASAN_ENV) $(MAKE) --no-print-directory BUILD=$(ASAN_DIR)-builds \
	    CFLAGS="-O1 -g $(SAN)" HOST_LTO= check-3link check-goal

# ---- valgrind -------------------------------------------------------------------
VG     := valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite
VG_DIR := $(BUILD)/valgrind

check-valgrind: $(BUILD)/rlarm | deps-check
	@rm -rf $(VG_DIR) && mkdir -p $(VG_DIR)
	$(VG) ./$(BUILD)/rlarm train --cycles 2 --trials 200 --checkpoint-every 1 --out $(VG_DIR)/run --force
	$(VG) ./$(BUILD)/rlarm train --resume --cycles 3 --trials 200 --out $(VG_DIR)/run
	$(VG) ./$(BUILD)/rlarm eval --tables $(VG_DIR)/run/tables.bin --out $(VG_DIR)/run >/dev/null
	@head -c 1000 $(VG_DIR)/run/tables.bin > $(VG_DIR)/truncated.bin
	@$(VG) ./$(BUILD)/rlarm eval --tables $(VG_DIR)/truncated.bin 2>$(VG_DIR)/refused.txt; \
	    rc=$$?; if [ $$rc -ne 2 ]; then cat $(VG_DIR)/refused.txt; \
	    echo "check-valgrind: a truncated file gave exit $$rc, want 2" >&2; exit 1; fi
	@echo "check-valgrind: train, resume, eval and a refused file: no error, no leak"

# ---- kill and resume ------------------------------------------------------------
check-kill: $(BUILD)/rlarm
	sh tests/kill_resume.sh ./$(BUILD)/rlarm $(BUILD)/kill

# ---- static analysis --------------------------------------------------------------
# cppcheck: every file of firmware/ and trainer/. The port's startup code compares
# the linker's section symbols (__data_start < __data_end), which cppcheck takes for
# pointers to different objects: that one finding is suppressed there.
CPPCHECK_FLAGS := -q --enable=warning,portability,performance --error-exitcode=1 \
                  --inline-suppr --std=c99 -Iinclude -Itrainer -D_POSIX_C_SOURCE=200809L \
                  --suppress=comparePointers:firmware/port/cortex-m/startup.c

# clang-tidy, on the host-compiled C (core, control loop in both builds, trainer, fuzz
# targets). The check set:
#   bugprone-*       likely bugs (narrowing, misplaced widening, suspicious string
#                    compares, sizeof mistakes, unchecked signal handlers...), except:
#     -bugprone-easily-swappable-parameters      style: flags every (lo, hi) pair
#     -bugprone-implicit-widening-of-multiplication-result  cell * RLARM_FUNCS is
#                    bounded by RLARM_CMAC_CAPACITY * RLARM_FUNCS, far below 2^32
#   clang-analyzer-* the static analyzer (null, leaks, uninitialized, dead stores),
#     except -clang-analyzer-valist.Uninitialized: clang 14 reports every correct
#     va_start/vfprintf pair on x86-64 (a known false positive)
#   cert-err34-c     atoi/sscanf number parsing that cannot report errors
#   cert-flp30-c     floating-point loop counters
#   cert-msc30-c, cert-msc50-c  rand(): all randomness must come from the PCG32
#   cert-str34-c     signed char to wider integer
#   misc-redundant-expression  x == x, a && a (and NaN tests done wrong)
TIDY_CHECKS := -*,bugprone-*,-bugprone-easily-swappable-parameters,$\
               -bugprone-implicit-widening-of-multiplication-result,$\
               clang-analyzer-*,-clang-analyzer-valist.Uninitialized,$\
               cert-err34-c,cert-flp30-c,cert-msc30-c,cert-msc50-c,cert-str34-c,$\
               misc-redundant-expression
TIDY_SRC  := $(CORE_SRC) $(CTRL_SRC) $(TRAINER_SRC) trainer/app/main.c $(wildcard tests/fuzz/*.c)
TIDY_ARGS := -std=c99 $(FPFLAGS) $(INC) -D_POSIX_C_SOURCE=200809L -DRLARM_CTRL_LEARN=1
# The three-link and goal builds compile other branches of the same sources.
TIDY_J3   := $(sort $(J3_SRC)) trainer/app/main.c
TIDY_GOAL := $(GOAL_SRC) trainer/app/main.c

check-static: | deps-check
	cppcheck $(CPPCHECK_FLAGS) firmware trainer
	clang-tidy --quiet --checks='$(TIDY_CHECKS)' --warnings-as-errors='*' $(TIDY_SRC) -- $(TIDY_ARGS)
	clang-tidy --quiet --checks='$(TIDY_CHECKS)' --warnings-as-errors='*' $(CTRL_SRC) -- $(TIDY_ARGS) -URLARM_CTRL_LEARN
	clang-tidy --quiet --checks='$(TIDY_CHECKS)' --warnings-as-errors='*' $(TIDY_J3) -- $(TIDY_ARGS) $(J3_DEFS)
	clang-tidy --quiet --checks='$(TIDY_CHECKS)' --warnings-as-errors='*' $(TIDY_GOAL) -- $(TIDY_ARGS) $(GOAL_DEFS)
	@echo "check-static: cppcheck and clang-tidy clean"

# ---- fuzzing --------------------------------------------------------------------------
FUZZ_SECONDS ?= 60
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_TARGETS := tables scenario
FUZZ_LIB_SRC := $(CORE_SRC) $(CTRL_SRC) $(TRAINER_SRC)
# Largest input per target: tables up to a few hundred cells, scenario files of a few lines.
FUZZ_MAXLEN_tables   := 8192
FUZZ_MAXLEN_scenario := 2048

$(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_LIB_SRC) Makefile $(ROBUST_MK) | deps-fuzz
	@mkdir -p $(dir $@)
	clang -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all $(FPFLAGS) \
	    $(INC) -DRLARM_CTRL_LEARN=1 -D_POSIX_C_SOURCE=200809L $< $(FUZZ_LIB_SRC) -o $@ -lm

# The regression replay: the same entry points, main() from replay.c, $(CC) and the
# sanitized objects of check-asan.
$(FUZZ_DIR)/replay_%: tests/fuzz/fuzz_%.c tests/fuzz/replay.c $(ASAN_LIB_O) Makefile $(ROBUST_MK)
	@mkdir -p $(dir $@)
	$(CC) $(WARN) -Wno-missing-prototypes $(SAN) $(HOST_CFLAGS) $(INC) $(filter %.c %.o,$^) -o $@ -lm

check-fuzz-corpus: $(foreach t,$(FUZZ_TARGETS),$(FUZZ_DIR)/replay_$(t))
	@for t in $(FUZZ_TARGETS); do \
	    echo "check-fuzz-corpus: $$t"; \
	    ASAN_OPTIONS=detect_leaks=1 ./$(FUZZ_DIR)/replay_$$t tests/fuzz/corpus/$$t/* || exit 1; \
	done

fuzz: $(foreach t,$(FUZZ_TARGETS),$(FUZZ_DIR)/fuzz_$(t))
	@for t in $(FUZZ_TARGETS); do \
	    mkdir -p $(FUZZ_DIR)/corpus-$$t; \
	    case $$t in tables) opt=-max_len=$(FUZZ_MAXLEN_tables) ;; \
	        *) opt="-max_len=$(FUZZ_MAXLEN_scenario) -dict=tests/fuzz/scenario.dict" ;; esac; \
	    echo "fuzz: $$t for $(FUZZ_SECONDS) s (log $(FUZZ_DIR)/$$t.log)"; \
	    ./$(FUZZ_DIR)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=1024 \
	        $$opt -print_final_stats=1 \
	        -artifact_prefix=$(FUZZ_DIR)/crash-$$t- \
	        $(FUZZ_DIR)/corpus-$$t tests/fuzz/corpus/$$t >$(FUZZ_DIR)/$$t.log 2>&1; \
	    rc=$$?; grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' $(FUZZ_DIR)/$$t.log; \
	    if [ $$rc -ne 0 ]; then tail -40 $(FUZZ_DIR)/$$t.log; \
	        echo "fuzz: $$t failed; the input is in $(FUZZ_DIR)/crash-$$t-*" >&2; exit 1; fi; \
	done

# ---- fault injection (issue 10) -----------------------------------------------------
# build/rlarm-fi: the trainer with trainer/io/fio.c built -DRLARM_FAULT_INJECT=1
# (RLARM_FI=[OP:]N[+] fails its Nth I/O call). check-faults walks N over every call of
# a short train, resume and eval (tests/fault_walk.sh); check-faults-long over runs of
# FAULT_CYCLES (12) cycles.
FI_DIR := $(BUILD)/fi
FIO_O  := $(BUILD)/host/trainer/io/fio.o
$(FI_DIR)/fio.o: trainer/io/fio.c Makefile $(ROBUST_MK) | deps-build
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(HOST_CFLAGS) $(INC) -DRLARM_FAULT_INJECT=1 -c $< -o $@
$(BUILD)/rlarm-fi: $(MAIN_O) $(filter-out $(FIO_O),$(TRAINER_O)) $(CORE_O) $(FI_DIR)/fio.o
	$(CC) $(CFLAGS) $^ -o $@ -lm

.PHONY: check-faults check-faults-long
CHECK_EXTRA += check-faults
FAULT_CYCLES ?= 12
check-faults: $(BUILD)/rlarm-fi
	sh tests/fault_walk.sh ./$(BUILD)/rlarm-fi $(BUILD)/faults 3
check-faults-long: $(BUILD)/rlarm-fi
	sh tests/fault_walk.sh ./$(BUILD)/rlarm-fi $(BUILD)/faults-long $(FAULT_CYCLES)

# Run folders that cannot be mixed: busy folders, disagreeing resumes, damaged logs,
# a failed --force (tests/run_folder.sh).
.PHONY: check-runfolder
CHECK_EXTRA += check-runfolder
check-runfolder: $(BUILD)/rlarm $(BUILD)/rlarm-fi
	sh tests/run_folder.sh ./$(BUILD)/rlarm ./$(BUILD)/rlarm-fi $(BUILD)/runfolder

# Inputs that used to be taken (tests/inputs.sh).
.PHONY: check-inputs
CHECK_EXTRA += check-inputs
check-inputs: $(BUILD)/rlarm
	sh tests/inputs.sh ./$(BUILD)/rlarm $(BUILD)/inputs
