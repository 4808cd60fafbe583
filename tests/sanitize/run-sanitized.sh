#!/usr/bin/env bash
# run-sanitized.sh BUILD: the host test suites built and run under ASan + UBSan in BUILD/asan
# (tests/sanitize.mk). Prints the sub-run's totals as "[  PASSED  ] N test(s)." and
# "[  FAILED  ] N test(s)..." so tests/tools/run-suites.sh counts every sanitized test; a failed
# build counts as one failure. Logs: BUILD/asan/build.log, BUILD/asan/test-logs/.
set -uo pipefail
outer=${1:-build}
tree=$outer/asan
mkdir -p "$tree"
# Run from `make test`, the outer make's flags (jobserver, BUILD=...) must not leak in.
unset MAKEFLAGS MFLAGS MAKELEVEL
# halt at the first report, with a stack; leaks are errors (LSan is on by default with ASan).
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=0:detect_leaks=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0}
start=$(date +%s)
if ! make -j2 --no-print-directory SANITIZE=1 BUILD="$tree" sanitize-build >"$tree/build.log" 2>&1; then
  echo "sanitized build failed (make SANITIZE=1 BUILD=$tree sanitize-build); last lines:"
  tail -n 40 "$tree/build.log"
  echo "[  PASSED  ] 0 test(s)."
  echo "[  FAILED  ] 1 test(s), listed below:"
  echo "[  FAILED  ] sanitized build"
  exit 1
fi
built=$(date +%s)
make --no-print-directory SANITIZE=1 BUILD="$tree" sanitize-run >"$tree/run.log" 2>&1
rc=$?
# indented, so that the sub-suites' own summary lines are not counted twice by run-suites.sh
sed 's/^/  | /' "$tree/run.log"
last=$(grep -aE '^[0-9]+ passed, [0-9]+ failed$' "$tree/run.log" | tail -n 1)
p=${last%% passed*}
f=${last#*passed, }; f=${f%% failed*}
if [[ -z "$last" ]]; then p=0; f=1; fi
if ((rc != 0 && f == 0)); then f=1; fi
echo "sanitized: build $((built - start)) s, run $(( $(date +%s) - built )) s"
echo "[  PASSED  ] $p test(s)."
if ((f > 0)); then
  echo "[  FAILED  ] $f test(s), listed below:"
  grep -a '^failed suites:' "$tree/run.log" | sed 's/^/[  FAILED  ] /'
  exit 1
fi
exit 0
