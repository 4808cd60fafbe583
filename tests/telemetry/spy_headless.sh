#!/usr/bin/env bash
# spy_headless.sh: the headless check of the viewer, and the record/replay round trip.
# Until the HIL run lands this runs against the test source hc-telem-testpub (every channel at
# 1 kHz for 4 s); hostsim/telemetry/spy-check.sh takes any command, the HIL run included.
# Checks: lcm-spy under Xvfb with the types jar finds the 3 types; a non-blank 1280x800
# screenshot is saved to build/telemetry/spy-check/lcm-spy.png; the recorded log decodes
# completely with every channel at 1 kHz and no sequence number missing; lcm-logplayer
# replays the log into a second recording that holds the same messages.
# Runs in a private network namespace as root (unshare -n), so it needs no host route.
set -uo pipefail
cd "$(dirname "$0")/../.."
if [[ $(id -u) -eq 0 && -z ${SPY_TEST_INNER:-} ]]; then
  exec env SPY_TEST_INNER=1 unshare -n "$0" "$@"
fi
source tests/tools/tap.sh
B=${BUILD:-build}
out=$B/telemetry/spy-check
rm -rf "$out"; mkdir -p "$out"
export TELEM_JAR=$B/lcm/hinfcontact_types.jar BIN=$B/bin SPY_ISOLATE=0
check "multicast route on lo" hostsim/telemetry/lcm-route.sh ensure

hostsim/telemetry/spy-check.sh "$out" "$BIN/hc-telem-testpub" --rate 1000 --duration 4 \
  >"$out/check.txt" 2>&1
expect_eq "spy-check exit status" 0 $?
sed 's/^/    /' "$out/check.txt"

found=$(grep -o 'Found [0-9]* LCM types' "$out/lcm-spy.log" 2>/dev/null | head -n1)
expect_eq "lcm-spy found the project's types" "Found 3 LCM types" "$found"
grep -q 'decoded view of .* did not open' "$out/check.txt"
expect_eq "decoded views opened" 1 $?
# What the viewer's table shows (spy.sh's SPY_PROBE): every channel received, decoded, none undecodable.
for ch in HC_BUS HC_CONTROLLER HC_TRUTH; do
  read -r _ _ n _ bad _ type < <(grep "^$ch " "$out/spy-counts.txt" 2>/dev/null) || n=0
  check "lcm-spy received $ch (${n:-0} messages, type ${type:-none})" test "${n:-0}" -gt 0 -a "${type:-x}" != -
  expect_eq "lcm-spy: $ch undecodable" 0 "${bad:-missing}"
done
grep -h '^hcspy:' "$out/lcm-spy.log" | head -n 5
geom=$(identify -format '%m %wx%h' "$out/lcm-spy.png" 2>&1)
expect_eq "screenshot is a 1280x800 PNG" "PNG 1280x800" "$geom"
# A blank (all black) Xvfb screen has standard deviation 0; lcm-spy's tables are far from it.
sd=$(convert "$out/lcm-spy.png" -colorspace gray -format '%[fx:standard_deviation]' info: 2>&1)
check "screenshot is not blank (stddev $sd > 0.1)" awk -v s="$sd" 'BEGIN { exit !(s > 0.1) }'

log=$out/spy-check.lcm
check "the log decodes completely" "$BIN/lcm2csv" "$log" "$out/csv"
for ch in HC_TRUTH HC_CONTROLLER HC_BUS; do
  rows=$(($(wc -l <"$out/csv/$ch.csv" 2>/dev/null || echo 1) - 1))
  expect_eq "$ch: 4000 messages in the log" 4000 "$rows"
done
"$BIN/lcm2csv" --stats "$log" >"$out/stats.txt"
expect_eq "no sequence number missing" 0 $?
# The publisher paces itself at 1000 Hz and prints the rate it achieved (below 1000 Hz only when
# the machine is loaded: that is the machine, not the telemetry). What the recorder and lcm-spy
# receive must keep up with it: the logged rate within 2 % of the achieved one.
achieved=$(sed -n "s/^hc-telem-testpub: .* achieved \([0-9.]*\) Hz.*/\1/p" "$out/check.txt")
check "the publisher reported its achieved rate (${achieved:-none} Hz of 1000 asked)" test -n "$achieved"
while read -r ch ev miss rest rate; do
  [[ $ch == HC_* ]] || continue
  check "$ch logged rate $rate Hz within 2% of the published ${achieved:-?} Hz" \
    awk -v r="$rate" -v a="${achieved:-0}" 'BEGIN { exit !(a > 0 && r > 0.98 * a && r < 1.02 * a) }'
done <"$out/stats.txt"

# Replay: lcm-logplayer publishes the log again; a second recording must hold the same
# messages (every column but log_utime, the receive time).
BIN=$BIN hostsim/telemetry/lcm-log.sh "$out/replay.lcm" lcm-logplayer -s 1 "$log" \
  >"$out/replay.txt" 2>&1
expect_eq "replay run exit status" 0 $?
check "the replay decodes completely" "$BIN/lcm2csv" "$out/replay.lcm" "$out/replay-csv"
for ch in HC_TRUTH HC_CONTROLLER HC_BUS; do
  if cmp -s <(cut -d, -f2- "$out/csv/$ch.csv") <(cut -d, -f2- "$out/replay-csv/$ch.csv"); then
    pass "$ch: replay holds the same messages"
  else
    fail "$ch: replay holds the same messages" \
      "$(diff <(cut -d, -f2- "$out/csv/$ch.csv") <(cut -d, -f2- "$out/replay-csv/$ch.csv") | head -n 4)"
  fi
done
echo "screenshot: $out/lcm-spy.png"
finish
