#!/usr/bin/env bash
# hil_live.sh: the telemetry of a real HIL run, watched live and checked afterwards.
#   1. While hostsim/hil/hil.sh runs contact_short (fw-linux against hostsim over vcan0, in the
#      QEMU VM where the kernel has no CAN), lcm-spy runs on this host under Xvfb with the types
#      jar (hostsim/telemetry/spy-check.sh) and receives the run through hil.sh's live relay
#      (hc-lcm-follow on run.lcm, HIL_LIVE=1): it finds the 3 types, a screenshot is taken
#      mid-run (build/telemetry/hil-live/spy/lcm-spy.png), and what the host received
#      (recorded beside the viewer) is the run's run.lcm, message by message.
#   2. hostsim/telemetry/check-run.sh on the run, with --spy: hostsim's HC_CONTROLLER and HC_BUS
#      equal can2lcm's on the run's bus.log message by message, utime included; HC_TRUTH equals
#      timeseries.csv to its printed precision; the applied torque is the torque frame of the
#      step before; the plots were drawn from the log; run.lcm replays (lcm-logplayer) into
#      lcm-spy, and a recording of the replay holds the same messages.
# Runs in a private network namespace as root (unshare -n): no host route is needed or changed.
set -uo pipefail
cd "$(dirname "$0")/../.."
if [[ $(id -u) -eq 0 && -z ${HIL_LIVE_INNER:-} ]]; then
  exec env HIL_LIVE_INNER=1 unshare -n "$0" "$@"
fi
source tests/tools/tap.sh
B=${BUILD:-build}
export BIN=${BIN:-$B/bin} TELEM_JAR=$B/lcm/hinfcontact_types.jar SPY_ISOLATE=0
out=$B/telemetry/hil-live
rm -rf "$out"; mkdir -p "$out"
check "multicast route on lo" hostsim/telemetry/lcm-route.sh ensure
run=$out/runs/contact_short

# 1. live: the screenshot once about 60 of the 1000 steps are in run.lcm (~1.6 kB per step)
SPY_SHOT_FILE=$run/run.lcm SPY_SHOT_BYTES=100000 SPY_SHOT_AFTER=1 \
  HIL_LIVE=1 hostsim/telemetry/spy-check.sh "$out/spy" hostsim/hil/hil.sh --out-root "$out/runs" \
  contact_short >"$out/live.txt" 2>&1
expect_eq "HIL run under the live viewer: exit status" 0 $?
grep -E '^hil: live|spy-check:|hc-lcm-record|^channel|^HC_' "$out/live.txt" | sed 's/^/    /'
grep -q 'run `make spy` in another terminal' "$out/live.txt"
expect_eq "hil.sh tells how to watch" 0 $?
found=$(grep -o 'Found [0-9]* LCM types' "$out/spy/lcm-spy.log" 2>/dev/null | head -n1)
expect_eq "lcm-spy found the project's types" "Found 3 LCM types" "$found"
grep -q 'CMD ended before SPY_SHOT_FILE' "$out/live.txt"
expect_eq "the screenshot was started while the run was going (run.lcm > 100 kB before its end)" 1 $?
grep -q 'decoded view of .* did not open' "$out/live.txt"
expect_eq "decoded views opened" 1 $?
geom=$(identify -format '%m %wx%h' "$out/spy/lcm-spy.png" 2>&1)
expect_eq "screenshot is a 1280x800 PNG" "PNG 1280x800" "$geom"
sd=$(convert "$out/spy/lcm-spy.png" -colorspace gray -format '%[fx:standard_deviation]' info: 2>&1)
check "screenshot is not blank (stddev $sd > 0.1)" awk -v s="$sd" 'BEGIN { exit !(s > 0.1) }'
grep -q ' 0 failed$' "$out/runs/live-relay.txt" && ! grep -q 'FAILED\|never appeared' "$out/runs/live-relay.txt"
expect_eq "live relay published every event ($(tail -n1 "$out/runs/live-relay.txt"))" 0 $?

# What the host received through the relay is the run's log (all columns but log_utime, the
# time of reception).
"$BIN/lcm2csv" "$run/run.lcm" "$out/run-csv" 2>/dev/null
check "run.lcm decodes" test -s "$out/run-csv/HC_TRUTH.csv"
"$BIN/lcm2csv" "$out/spy/spy-check.lcm" "$out/live-csv" 2>/dev/null
for ch in HC_TRUTH HC_CONTROLLER HC_BUS; do
  n=$(($(wc -l <"$out/run-csv/$ch.csv") - 1))
  if cmp -s <(cut -d, -f2- "$out/run-csv/$ch.csv") <(cut -d, -f2- "$out/live-csv/$ch.csv" 2>/dev/null); then
    pass "$ch: received live on the host = run.lcm ($n messages)"
  else
    fail "$ch: received live on the host = run.lcm" \
      "$(diff <(cut -d, -f2- "$out/run-csv/$ch.csv") <(cut -d, -f2- "$out/live-csv/$ch.csv") | head -n 4)"
  fi
done
# What the viewer's table showed (spy.sh's SPY_PROBE): every channel decoded, none undecodable.
for ch in HC_BUS HC_CONTROLLER HC_TRUTH; do
  read -r _ _ n _ bad _ type < <(grep "^$ch " "$out/spy/spy-counts.txt" 2>/dev/null) || n=0
  check "lcm-spy live: received $ch (${n:-0} messages, type ${type:-none})" test "${n:-0}" -gt 0 -a "${type:-x}" != -
  expect_eq "lcm-spy live: $ch undecodable" 0 "${bad:-missing}"
done
grep -h '^hcspy:' "$out/spy/lcm-spy.log" | head -n 5
# The rate the viewer saw (the lockstep loop's speed, below 1 kHz in the TCG VM).
"$BIN/lcm2csv" --stats "$out/spy/spy-check.lcm" | sed 's/^/    live: /'

# 2. the run's telemetry, and its replay into lcm-spy
hostsim/telemetry/check-run.sh "$run" --spy >"$out/check-run.txt" 2>&1
st=$?
sed 's/^/    /' "$out/check-run.txt"
while IFS= read -r line; do
  case $line in
    "check-run: ok    "*) pass "${line#check-run: ok    }" ;;
    "check-run: FAIL  "*) fail "${line#check-run: FAIL  }" "see $out/check-run.txt" ;;
  esac
done <"$out/check-run.txt"
expect_eq "check-run.sh exit status" 0 "$st"
n=$(grep -c '^check-run: ' "$out/check-run.txt")
check "check-run.sh ran all its checks ($n >= 9)" test "$n" -ge 9
# 3. the plots come from the log: drawn again in a copy holding only run.lcm (and summary.json
# for the titles), they are the run's plots, pixel for pixel. (From timeseries.csv they can
# differ by an autoscaled axis: the log keeps every bit, e.g. z = 0.020000000000000129 m, which
# %.9g prints as 0.02; check-run.sh above compared the two to the CSV's precision.)
rm -rf "$out/plot-log"; mkdir -p "$out/plot-log"
cp "$run/summary.json" "$run/run.lcm" "$out/plot-log/"
hostsim/hil/plot.sh "$out/plot-log" >"$out/plot-log.txt" 2>&1
expect_eq "plot.sh from run.lcm alone: exit status" 0 $?
for p in force position contact_zoom; do
  d=$(compare -metric AE "$run/$p.png" "$out/plot-log/$p.png" null: 2>&1)
  expect_eq "$p.png is the plot drawn from run.lcm (differing pixels)" 0 "$d"
done
echo "screenshots: $out/spy/lcm-spy.png (live) $run/spy/lcm-spy.png (replay)"
finish
