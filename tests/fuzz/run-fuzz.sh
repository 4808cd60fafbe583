#!/usr/bin/env bash
# run-fuzz.sh TARGET...: for each target (spec, scenario, summary, lcm_log; can runs tests/can/test_fuzz.sh),
# first replay every seed and regression input one by one, then fuzz for FUZZ_SECONDS (default
# 10) from those seeds. Any crash, sanitizer report, property abort, timeout (5 s) or memory blow-up
# (-rss_limit_mb=1024, -malloc_limit_mb=256) fails, and the reproducer is saved under
# BUILD/fuzz/findings/ with the command to replay it. Prints runs and execs/s per target and the
# tap.sh summary. Env: BIN (build/bin), FUZZ_SECONDS, FUZZ_FINDINGS (where reproducers go),
# FUZZ_REPLAY_ONLY (comma-separated targets replayed but not fuzzed).
set -uo pipefail
BIN=${BIN:-build/bin}
secs=${FUZZ_SECONDS:-10}
findings=${FUZZ_FINDINGS:-$(dirname "$BIN")/fuzz/findings}
source tests/tools/tap.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$findings"
export TMPDIR=$tmp

seeds_of() {
  case $1 in
    spec) echo codegen/specs tests/codegen/bad_specs tests/codegen/fuzz_corpus ;;
    scenario) echo hostsim/scenarios tests/hostsim/fuzz_corpus ;;
    summary) echo tests/hostsim/fuzz_summary_corpus ;;
    lcm_log) mkdir -p "$tmp/lcmseed" && "$BIN/fuzz_lcm_seed" "$tmp/lcmseed" && echo "$tmp/lcmseed" tests/telemetry/fuzz_corpus ;;
  esac
}
dict_of() {
  case $1 in
    spec) echo tests/codegen/fuzz_spec.dict ;;
    scenario) echo tests/hostsim/fuzz_scenario.dict ;;
    *) echo "" ;;
  esac
}

opts=(-timeout=5 -rss_limit_mb=1024 -malloc_limit_mb=256 -max_len=8192)
for t in "$@"; do
  if [[ $t == can ]]; then
    # can/'s own suite (seeds inline there); its summary lines are indented so they are not counted twice
    if FUZZ_SECONDS=$secs BIN=$BIN tests/can/test_fuzz.sh >"$tmp/can.log" 2>&1; then
      pass "can fuzz targets: $(grep -c OK "$tmp/can.log") of fuzz_can_unpack, fuzz_can_candump clean for ${secs} s each"
    else
      fail "can fuzz targets" "tests/can/test_fuzz.sh failed"
    fi
    grep -a 'OK\|ERROR' "$tmp/can.log" | sed 's/^/  | /'
    continue
  fi
  bin=$BIN/fuzz_$t
  seeds=$(seeds_of "$t") || { fail "fuzz_$t" "cannot write its seeds"; continue; }
  files=$(find $seeds -type f ! -name 'README*' 2>/dev/null | sort)
  n=$(echo "$files" | grep -c . || true)
  # 1. replay: every seed and regression input, each run once
  if "$bin" "${opts[@]}" $files >"$tmp/$t.replay" 2>&1; then
    pass "fuzz_$t: replays $n seed and regression inputs clean"
  else
    fail "fuzz_$t replay" "an input of $seeds fails; last lines:"
    tail -n 30 "$tmp/$t.replay"
  fi
  if [[ ",${FUZZ_REPLAY_ONLY:-}," == *",$t,"* ]]; then continue; fi
  # 2. fuzz from them for $secs
  mkdir -p "$tmp/$t.corpus"
  d=$(dict_of "$t")
  "$bin" "${opts[@]}" -max_total_time="$secs" -seed=1 -print_final_stats=1 ${d:+-dict=$d} \
    -artifact_prefix="$findings/$t-" "$tmp/$t.corpus" $seeds >"$tmp/$t.log" 2>&1
  rc=$?
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$tmp/$t.log" | grep -oE '[0-9]+$' || echo 0)
  eps=$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$tmp/$t.log" | grep -oE '[0-9]+$' || echo 0)
  cov=$(grep -oE 'cov: [0-9]+' "$tmp/$t.log" | tail -n 1)
  if ((rc == 0)); then
    pass "fuzz_$t: $runs runs in ${secs} s ($eps exec/s, $cov), no finding"
  else
    fail "fuzz_$t" "exit $rc; reproducer in $findings (replay: $bin FILE); last lines:"
    tail -n 40 "$tmp/$t.log"
  fi
done
finish
