#!/usr/bin/env bash
# run-suites.sh [options] LOGDIR SUITE...: run each test suite, keep its output in
# LOGDIR/<name>.log, and sum the results. A suite is an executable that prints cmocka/GoogleTest-
# style summary lines "[  PASSED  ] N test..." and "[  FAILED  ] N test..." (shell suites use
# tests/tools/tap.sh, which prints the same). Ends with "N passed, N failed" and exits non-zero
# if anything failed. A suite counts as one failure when it
#   - exits non-zero without reporting a failure (a crash, a missing tool),
#   - exits 0 without reporting any test at all (0 of 0 is not a pass),
#   - runs longer than its timeout (killed; the log keeps what it printed).
# Options:
#   --timeout S          default per-suite timeout in seconds [SUITE_TIMEOUT or 900]
#   --timeout-for P=S    timeout S for the suites whose path matches the glob P (repeatable;
#                        the last match wins)
#   --build CMD          run CMD (through bash) after the background suite started and before
#                        the others; a failing CMD fails the run before any suite (used by
#                        `make test` to overlap the normal build with the sanitized tree's)
#   --background SUITE   start SUITE first, at the lowest CPU priority (nice 19), beside the
#                        build and the other suites, and collect it last: it fills the core the
#                        single-threaded suites (the vcan VM) leave idle
# Example: run-suites.sh build/test-logs build/tests/can/test_proto tests/hostsim/test_hil.sh
set -uo pipefail
default_timeout=${SUITE_TIMEOUT:-900} build_cmd= background= per=()
while (($#)); do
  case $1 in
    --timeout) default_timeout=$2; shift 2 ;;
    --timeout-for) per+=("$2"); shift 2 ;;
    --build) build_cmd=$2; shift 2 ;;
    --background) background=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    --) shift; break ;;
    -*) echo "run-suites.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
(($# >= 1)) || { echo "usage: run-suites.sh [options] LOGDIR SUITE... (--help)" >&2; exit 2; }
logdir=$1; shift
mkdir -p "$logdir"
total_pass=0 total_fail=0 start_all=$(date +%s)
failed_suites=()

log_of() { echo "$logdir/$(echo "$1" | sed 's#^build/##; s#/#_#g').log"; }
timeout_of() {
  local t=$default_timeout p
  for p in "${per[@]+"${per[@]}"}"; do
    # shellcheck disable=SC2053  # the pattern is a glob on purpose
    [[ $1 == ${p%=*} ]] && t=${p##*=}
  done
  echo "$t"
}
# run_one SUITE: runs it under its timeout into its log; prints nothing.
run_one() {
  timeout --kill-after=10 "$(timeout_of "$1")" "$1" >"$(log_of "$1")" 2>&1
}
# account SUITE RC SECONDS: reads the log, prints the suite's line, adds to the totals.
account() {
  local s=$1 rc=$2 secs=$3 log p f why=
  log=$(log_of "$s")
  p=$(grep -aE '^\[  PASSED  \] [0-9]+ test' "$log" | awk '{s+=$4} END {print s+0}')
  f=$(grep -aE '^\[  FAILED  \] [0-9]+ test' "$log" | awk '{s+=$4} END {print s+0}')
  if ((rc == 124 || rc == 137)); then
    why="timed out after $(timeout_of "$s") s"; f=$((f + 1))
  elif ((rc != 0 && f == 0)); then
    why="exit $rc without a reported failure"; f=1
  elif ((rc == 0 && p == 0 && f == 0)); then
    why="exit 0 without reporting any test"; f=1
  fi
  if ((f > 0)); then
    failed_suites+=("$s")
    echo "-- output of $s (exit $rc${why:+: $why}):"
    tail -n 80 "$log"
  fi
  printf '   %d passed, %d failed (%ds)%s  log: %s\n' "$p" "$f" "$secs" "${why:+ [$why]}" "$log"
  total_pass=$((total_pass + p)); total_fail=$((total_fail + f))
}

bg_pid= bg_start=
if [[ -n $background ]]; then
  bg_start=$(date +%s)
  printf '== %s (in the background, nice 19)\n' "$background"
  nice -n 19 bash -c "$(declare -f log_of timeout_of run_one); logdir='$logdir' default_timeout='$default_timeout'; per=($(printf '%q ' "${per[@]+"${per[@]}"}")); run_one '$background'; rc=\$?; date +%s >'$logdir/.background-end'; exit \$rc" &
  bg_pid=$!
fi
if [[ -n $build_cmd ]]; then
  bstart=$(date +%s)
  if ! bash -c "$build_cmd"; then
    echo "run-suites.sh: the build failed: $build_cmd"
    [[ -n $bg_pid ]] && { kill -- "$bg_pid" 2>/dev/null; pkill -P "$bg_pid" 2>/dev/null; }
    echo "0 passed, 1 failed"
    exit 1
  fi
  echo "== build: $(( $(date +%s) - bstart )) s"
fi
for s in "$@"; do
  [[ $s == "$background" ]] && continue
  printf '== %s\n' "$s"
  start=$(date +%s)
  run_one "$s"
  account "$s" $? $(( $(date +%s) - start ))
done
if [[ -n $bg_pid ]]; then
  printf '== %s (collected from the background)\n' "$background"
  wait "$bg_pid"
  rc=$?
  account "$background" "$rc" $(( $(cat "$logdir/.background-end" 2>/dev/null || date +%s) - bg_start ))
fi
if ((${#failed_suites[@]})); then echo "failed suites: ${failed_suites[*]}"; fi
echo "wall time: $(( $(date +%s) - start_all )) s"
echo "$total_pass passed, $total_fail failed"
((total_fail == 0))
