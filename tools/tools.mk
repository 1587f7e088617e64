# tools.mk - analysis and figures (issue 4); included by the top-level Makefile.
#
#   make figures        every figure of the last `make train` (runs/last), the Case 1 /
#                       Case 2 overlay (training runs/case1-s1 and runs/case2-s1 first
#                       if missing), the three-link run runs/case2-3link-s1 (learning
#                       curve and workspace motions; trained first if missing) and the
#                       table-size study if it exists, into $(FIG_DIR)
#   make summary        the Markdown summary of every run under runs/ beside the paper
#   make readme-figures the main figures copied into tools/readme/ (for the README)
#   make check-py       the Python tools' tests (part of `make check`)
#
# Variables: FIG_DIR (runs/figures), FIG_FORMAT (png|svg), FIG_SCENARIO (the scenario
# file the runs used, if not the default), FIG_RUNS (more runs to draw, besides runs/last).

FIG_DIR      ?= runs/figures
FIG_FORMAT   ?= png
FIG_SCENARIO ?=
FIG_RUNS     ?=
FIG_TABLESIZE ?= runs/tablesize/tablesize.csv
TOOLS_PY     := $(wildcard tools/*.py tools/tests/*.py)

.PHONY: figures summary readme-figures check-py deps-figures

deps-figures:
	@$(DEPS) figures
	@[ -n "$(PYTHON)" ] || { echo "tools: no python3 with numpy (apt-get install python3-numpy)" >&2; exit 1; }

# runs/last is recorded before the overlay's runs are trained, and pointed back at
# the same run afterwards, so that "the last make train" stays the one you ran.
figures: deps-figures
	@if [ ! -e runs/last/log.csv ]; then \
	    echo "figures: no runs/last: running make train first"; \
	    $(MAKE) --no-print-directory train || exit 1; \
	fi; \
	last=$$(readlink runs/last); \
	for c in case1 case2 case2-3link; do \
	    if [ ! -e runs/$$c-s1/log.csv ]; then \
	        echo "figures: no runs/$$c-s1 for the Case 1 / Case 2 overlay: make train CASE=$$c SEED=1"; \
	        $(MAKE) --no-print-directory train CASE=$$c SEED=1 || exit 1; \
	    fi; \
	done; \
	if [ -n "$$last" ] && [ "$$(readlink runs/last)" != "$$last" ]; then \
	    ln -sfn "$$last" runs/last && echo "figures: runs/last points at $$last again"; \
	fi; \
	compare=$$(for d in runs/case1-s* runs/case2-s*; do [ -f $$d/log.csv ] && echo $$d; done); \
	$(PYTHON) tools/figures.py --run runs/last $(foreach r,runs/case2-3link-s1 $(FIG_RUNS),--run $(r)) \
	    --compare $$compare --tablesize $(FIG_TABLESIZE) --out $(FIG_DIR) \
	    --format $(FIG_FORMAT) --rlarm $(BUILD)/rlarm $(if $(FIG_SCENARIO),--scenario $(FIG_SCENARIO))

summary: deps-figures
	@runs=$$(for d in runs/*/; do [ -f $${d}log.csv ] && echo $${d%/}; done); \
	if [ -z "$$runs" ]; then echo "summary: no run with a log.csv under runs/ (make train first)" >&2; exit 1; fi; \
	$(PYTHON) tools/summary.py $$runs

readme-figures: figures
	$(PYTHON) tools/figures.py --copy-main tools/readme --out $(FIG_DIR)

check-py: deps-check
	@[ -n "$(PYTHON)" ] || { echo "check-py: no python3 with numpy (apt-get install python3-numpy)" >&2; exit 1; }
	$(PYTHON) -m pytest -q -p no:cacheprovider tools/tests

CHECK_EXTRA += check-py
