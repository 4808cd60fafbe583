#!/usr/bin/env bash
# The fault-injection cases (hostsim/faults/cases/*.toml) as lockstep HIL runs in ONE vcan runner
# boot, checked against the issue's required behaviour by faulttable --check (one check per line:
# every injected fault detected and counted, bad frames change nothing, isolated losses bridged
# with bounded excursion, bursts >= 3 latch SENSOR_TIMEOUT within the limit with the gravity hold
# g(q) in the FAULT frame, range -> Q_RANGE in the same step, dead controller -> plant zero
# torque within its watchdog, dead plant -> firmware SENSOR_TIMEOUT and hold, recovery only after
# clear + arm + run, every torque frame valid and finite, bus.log readable line by line), plus the
# logs of the killed simulation: bus.log and run.lcm readable up to the kill.
set -uo pipefail
cd "$(dirname "$0")/../.."
source tests/tools/tap.sh
root=${BUILD:-build}/faults-test
rm -rf "$root"
log=$root.log
mkdir -p "$root"
BIN=${BIN:-build/bin} hostsim/faults/faults.sh --check --out-root "$root" >"$log" 2>&1
rc=$?
sed -n '/^| case/,/^$/p' "$log"
check "faults.sh ran every case (exit $rc, log $log)" test -s "$root/summary.json"
n=0
while IFS= read -r line; do
  n=$((n + 1))
  case $line in
    PASS*) pass "${line#PASS }" ;;
    FAIL*) fail "${line#FAIL }" "outside the required behaviour" ;;
  esac
done < <(grep -E '^(PASS|FAIL) ' "$log")
ncases=$(ls hostsim/faults/cases/*.toml | wc -l)
((n >= 4 * ncases)) && pass "checks ran for every case ($n checks, $ncases cases)" ||
  fail "checks ran" "expected >= $((4 * ncases)) checks, got $n"
expect_eq "summary.json has one object per case" "$ncases" "$(grep -c '"case":' "$root/summary.json" 2>/dev/null)"
# The killed simulation's logs: every line of bus.log complete and parsed (candecode), the frames
# of the steps before the kill present; run.lcm readable up to its last complete event.
kp=$root/kill_plant
if [[ -s $kp/bus.log ]]; then
  mkdir -p "$root/kill_plant-csv"
  check "kill_plant: bus.log decodes (candecode)" "${BIN:-build/bin}/candecode" -o "$root/kill_plant-csv" "$kp/bus.log"
  # the kill comes at step 600 (t = 0.6 s): the sensor frames of step 599 (seq 599 mod 16 = 7)
  # and the torque answering them were logged by the drain before the kill
  s1=$(grep -c ' 010#' "$kp/bus.log")
  ((s1 >= 600)) && pass "kill_plant: the sensor frames up to the kill are in bus.log ($s1 SENSOR_1 frames)" ||
    fail "kill_plant: sensor frames up to the kill" "expected >= 600 SENSOR_1 frames, got $s1"
else
  fail "kill_plant: bus.log" "missing"
fi
if [[ -e $kp/run.lcm ]]; then
  stats=$("${BIN:-build/bin}/lcm2csv" --stats "$kp/run.lcm" 2>&1)
  lrc=$?
  echo "$stats" | sed 's/^/  lcm2csv: /'
  # SIGKILL may cut the last event: then lcm2csv names that (and only that) and exits 1, after
  # counting every complete event; a log ending on an event boundary exits 0
  if ((lrc == 0)) || { ((lrc == 1)) && grep -q 'the last event is cut short (truncated log)' <<<"$stats" &&
       ! grep -qE 'not an LCM event|event header|did not decode' <<<"$stats"; }; then
    pass "kill_plant: run.lcm reads to its last complete event (lcm2csv --stats exit $lrc)"
  else
    fail "kill_plant: run.lcm reads to its last complete event" "lcm2csv --stats exit $lrc: $stats"
  fi
  truth=$(echo "$stats" | awk '/HC_TRUTH/ { for (i = 1; i <= NF; i++) if ($i ~ /^[0-9]+$/) { print $i; exit } }')
  ((${truth:-0} >= 1)) && pass "kill_plant: run.lcm holds HC_TRUTH events up to the kill (${truth:-0})" ||
    fail "kill_plant: run.lcm events" "no HC_TRUTH events: $stats"
fi
finish
