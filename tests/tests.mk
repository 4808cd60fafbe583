# tests/tests.mk: the project-wide entry points. Suites themselves are registered by each
# folder's .mk (TEST_SUITES += <executable>); tests/tools/run-suites.sh runs and sums them.

# make demo: the main job. Installs what is missing, generates the paper's compensator (and the
# comparison designs), builds firmware and hostsim, and runs the HIL demo over a real vcan0
# (natively, or in the QEMU VM): the paper's contact task for each design and the stiffness
# sweep, one summary table, plots under $(BUILD)/hil/.
.PHONY: demo
demo: deps
	$(Q)$(MAKE) --no-print-directory hil-demo
