#!/usr/bin/env bash
# run-suites.sh LOGDIR SUITE...: run each test suite, keep its output in LOGDIR/<name>.log,
# and sum the results. A suite is an executable that prints cmocka/GoogleTest-style summary
# lines "[  PASSED  ] N test..." and "[  FAILED  ] N test..." (shell suites use
# tests/tools/tap.sh, which prints the same). A suite that exits non-zero without reporting a
# failure (a crash, a missing tool) counts as one failure. Ends with "N passed, N failed" and
# exits non-zero if anything failed.
set -uo pipefail
logdir=$1; shift
mkdir -p "$logdir"
total_pass=0 total_fail=0
failed_suites=()
for s in "$@"; do
  name=$(echo "$s" | sed 's#^build/##; s#/#_#g')
  log="$logdir/$name.log"
  printf '== %s\n' "$s"
  start=$(date +%s)
  "$s" >"$log" 2>&1
  rc=$?
  p=$(grep -aE '^\[  PASSED  \] [0-9]+ test' "$log" | awk '{s+=$4} END {print s+0}')
  f=$(grep -aE '^\[  FAILED  \] [0-9]+ test' "$log" | awk '{s+=$4} END {print s+0}')
  if ((rc != 0 && f == 0)); then f=1; fi
  if ((rc == 0 && f > 0)); then rc=1; fi
  if ((f > 0)); then
    failed_suites+=("$s")
    echo "-- output of $s (exit $rc):"
    tail -n 80 "$log"
  fi
  printf '   %d passed, %d failed (%ds)  log: %s\n' "$p" "$f" $(( $(date +%s) - start )) "$log"
  total_pass=$((total_pass + p)); total_fail=$((total_fail + f))
done
if ((${#failed_suites[@]})); then echo "failed suites: ${failed_suites[*]}"; fi
echo "$total_pass passed, $total_fail failed"
((total_fail == 0))
