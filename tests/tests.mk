# tests/tests.mk: the project-wide entry points `make test`, `make check` and `make demo`.
# Suites themselves are registered by each folder's .mk (TEST_SUITES += <executable>);
# tests/tools/run-suites.sh runs and sums them.
#
#   SUITES        names of the suites `make test` runs (default: all). A name is a suite's file
#                 name without extension, or that with folders before it: `make test
#                 SUITES="test_proto hostsim/test_hil"`. `make list-suites` prints them.
#   SUITE_TIMEOUT per-suite timeout in seconds [900]; SUITE_TIMEOUTS below raise it for the
#                 suites that need longer.

# Suites that start the vcan VM (a TCG guest 10-30x slower than the host), derived from what
# their scripts call: the scripts under tests/ that call tests/vm/with-vcan, hostsim/hil/hil.sh
# or hostsim/faults/faults.sh, as suites themselves or through the generated wrapper
# $(BUILD)/<dir>/<name> of tests/<dir>/<name>.sh (can/can.mk's test_vcan, test_hccmd).
VM_SCRIPTS := $(shell grep -lE 'tests/vm/with-vcan|hostsim/hil/hil\.sh|hostsim/faults/faults\.sh' \
  $(wildcard tests/*/*.sh) 2>/dev/null)
suite_script_of = $(1) tests/$(notdir $(patsubst %/,%,$(dir $(1))))/$(notdir $(1)).sh
VM_SUITES = $(foreach s,$(TEST_SUITES),$(if $(filter $(VM_SCRIPTS),$(call suite_script_of,$(s))),$(s)))

suite_name = $(basename $(notdir $(1)))
SUITES ?=
SELECTED_SUITES = $(if $(SUITES),$(foreach s,$(TEST_SUITES),$(if $(filter $(SUITES) $(addprefix %/,$(SUITES)),\
  $(basename $(s))),$(s))),$(TEST_SUITES))

SUITE_TIMEOUT ?= 900
# Measured on 2 cores (README, "Tests"): the sanitized tree's cold build is ~20 min of it.
SUITE_TIMEOUTS = --timeout-for '*sanitize-suite=3600' --timeout-for '*test_faults.sh=1800' \
  --timeout-for '*test_hil.sh=1500'
RUN_SUITES = tests/tools/run-suites.sh --timeout $(SUITE_TIMEOUT) $(SUITE_TIMEOUTS)

# make test: builds (in parallel) and runs every suite; the last line is "N passed, N failed".
# The sanitized tree (tests/sanitize.mk) builds and runs in the background at the lowest CPU
# priority from the start, beside the normal build and the suites that leave a core idle.
## make test [SUITES=..]  build and run every suite (or those named); last line "N passed, N failed"
## SUITES    suites `make test` runs, by name (`make list-suites`) [all]
## SUITE_TIMEOUT  per-suite timeout in seconds, longer for the suites in SUITE_TIMEOUTS [900]
## make list-suites  every suite's name and path
.PHONY: test test-build check check-build list-suites
test: deps
	$(Q)$(if $(SELECTED_SUITES),,echo 'make test: SUITES="$(SUITES)" names no suite (make list-suites)' >&2; exit 2)
	$(Q)$(MAKE) --no-print-directory $(SANITIZE_SUITE)
	$(Q)$(RUN_SUITES) $(if $(and $(filter $(SANITIZE_SUITE),$(SELECTED_SUITES)),$(word 2,$(SELECTED_SUITES))),--background $(SANITIZE_SUITE)) \
	  --build '$(MAKE) --no-print-directory $(PARALLEL) test-build SUITES="$(SUITES)"' \
	  $(BUILD)/test-logs $(SELECTED_SUITES)

test-build: $(filter-out $(SANITIZE_SUITE),$(SELECTED_SUITES)) $(TEST_DEPS)

list-suites:
	@$(foreach s,$(TEST_SUITES),echo '$(call suite_name,$(s))  $(s)';)

# make check: the fast tier, run every few minutes: every unit suite and the in-process HIL loop
# (hilsim); no VM, no sanitized tree, no fuzzing. Builds in parallel; logs in $(BUILD)/check-logs.
## make check     the fast tier: unit suites and hilsim; no VM, no sanitized tree, no fuzzing
CHECK_EXCLUDE = $(VM_SUITES) $(SANITIZE_SUITE) $(FUZZ_SUITE) $(BUILD)/can/test_fuzz
CHECK_SUITES = $(filter-out $(CHECK_EXCLUDE),$(TEST_SUITES))
check:
	$(Q)$(MAKE) --no-print-directory $(PARALLEL) check-build
	$(Q)$(RUN_SUITES) $(BUILD)/check-logs $(CHECK_SUITES)
check-build: $(CHECK_SUITES) $(filter-out $(VM_IMAGE_STAMP) $(BIN)/fuzz_%,$(TEST_DEPS))

# make demo: the main job. Installs what is missing, builds (in parallel) everything the demo
# runs or checks, and runs the HIL demo over a real vcan0 (natively, or in the QEMU VM): the
# paper's contact task for each design, the stiffness sweep and the contact-event runs, one
# summary table, plots under $(BUILD)/hil/, every figure and every run's telemetry checked.
# The last line is "demo: N checks passed, N failed"; any failed check fails the demo.
## make demo      the main job: build, HIL runs of the designs over vcan0, every figure checked
DEMO_DEPS = $(HIL_DEPS) $(TELEM_TOOLS) $(VM_IMAGE_STAMP)
.PHONY: demo demo-build
demo: deps
	$(Q)$(MAKE) --no-print-directory $(PARALLEL) demo-build
	$(Q)$(MAKE) --no-print-directory hil-demo
demo-build: $(DEMO_DEPS)
TEST_SUITES += tests/tools/test_help.sh
# no string reaches a shell anywhere in the tree (can/linux/README.md, "The rule for bad input")
TEST_SUITES += tests/tools/test_no_shell.sh

# make report: the README tables of figures (README.md, hostsim/README.md, hostsim/faults,
# tests/bench, codegen/emit), generated from the JSON that `make demo`, `make gen` and hinfgen
# wrote; nothing is typed by hand.
.PHONY: report
## make report    rewrite the README tables of figures from build/gen/*/report.json and build/hil/*/summary.json
## HIL_DIR   the HIL runs `make report` reads [$(BUILD)/hil, make demo's]
HIL_DIR ?= $(BUILD)/hil
report: $(BIN)/hiltable
	$(Q)tests/tools/report.sh $(BUILD) $(HIL_DIR)
TEST_SUITES += tests/tools/test_demo_deps.sh
