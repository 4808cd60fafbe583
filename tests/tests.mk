# tests/tests.mk: the project-wide test entry points. Suites themselves are registered by each
# folder's .mk (TEST_SUITES += <executable>); tests/tools/run-suites.sh runs and sums them.

.PHONY: demo
demo: deps
	@echo 'demo: not built yet: the HIL demo lands with hostsim (issue 7).'
	@false
