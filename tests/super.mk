# super.mk - the sensor supervisor in closed loop (issue 10); included by the Makefile.
#
#   make check-super   (part of make check) tests/super_study.c on the check's small
#                      tables: zero false alarms over >= 100,000 clean steps, every
#                      fault class flagged at >= 80% of its starts
#   make super-study   the README's table: SUPER_TABLES (Case 2, 200 cycles by default,
#                      trained into build/super/ when missing) with SUPER_RANDOM random starts
SUPER_RANDOM ?= 3000
SUPER_TABLES ?= $(BUILD)/super/case2/tables.bin
$(BUILD)/super_study: tests/super_study.c $(TRAINER_O) $(CORE_O) tests/super.mk
	$(CC) $(WARN) $(HOST_CFLAGS) $(INC) $(filter %.c %.o,$^) -o $@ -lm

$(BUILD)/super/case2/tables.bin: $(BUILD)/rlarm
	./$(BUILD)/rlarm train --preset case2 --cycles 200 --seed 1 --out $(dir $@) --force >/dev/null

.PHONY: check-super super-study
CHECK_EXTRA += check-super
check-super: $(BUILD)/super_study $(CK)/direct/tables.bin $(CK)/hashed/tables.bin
	./$(BUILD)/super_study --check --random 1500 $(CK)/direct/tables.bin $(CK)/hashed/tables.bin
super-study: $(BUILD)/super_study $(SUPER_TABLES) $(CK)/direct/tables.bin $(CK)/hashed/tables.bin
	./$(BUILD)/super_study --check --random $(SUPER_RANDOM) $(SUPER_TABLES) $(CK)/direct/tables.bin $(CK)/hashed/tables.bin
