# coverage.mk - branch coverage of firmware/ (the core and the control step) under the
# unit tests (issue 10); included by the Makefile.
#
#   make check-coverage  (part of make check) the unit tests, the three-link tests and
#                        the closed-loop supervisor check on a build of firmware/core and
#                        firmware/ctrl with --coverage; gcovr's branch coverage of them
#                        must be at least COV_MIN percent. tests/coverage.txt lists every
#                        branch left uncovered and why.
COV_DIR := $(BUILD)/cov
COV_MIN ?= 95
COV_FW_O := $(call obj,$(COV_DIR),$(CORE_SRC) $(CTRL_SRC))
COV_FLAGS := -O2 --coverage

.PHONY: check-coverage deps-coverage
deps-coverage:
	@$(DEPS) coverage

$(COV_DIR)/firmware/%.o: firmware/%.c Makefile tests/coverage.mk | deps-check
	@mkdir -p $(dir $@)
	$(CC) $(CORE_WARN) $(HOST_CFLAGS) $(COV_FLAGS) $(FW_INC) -c $< -o $@

$(COV_DIR)/run_tests: $(TEST_O) $(TRAINER_O) $(COV_FW_O)
	$(CC) $(CFLAGS) --coverage $^ -o $@ $$(pkg-config --libs check) -lm

CHECK_EXTRA += check-coverage
check-coverage: $(COV_DIR)/run_tests | deps-coverage
	@find $(COV_DIR) -name '*.gcda' -delete
	@CK_FORK=no ./$(COV_DIR)/run_tests > $(COV_DIR)/tests.log 2>&1 || { tail -20 $(COV_DIR)/tests.log; exit 1; }
	gcovr --root . --object-directory $(COV_DIR) --filter 'firmware/core/' --filter 'firmware/ctrl/' \
	    --branches --exclude-unreachable-branches --exclude-throw-branches \
	    --fail-under-branch $(COV_MIN) --txt $(COV_DIR)/branches.txt --print-summary
	@cat $(COV_DIR)/branches.txt
