#!/usr/bin/env bash
# spy-check.sh OUTDIR CMD [ARGS...]: the headless check of the viewer. While CMD publishes
# telemetry (a HIL run, or hc-telem-testpub), run lcm-spy with the types jar under Xvfb, record
# the traffic with lcm-log.sh, open the decoded views of some channels, and save a screenshot.
# Writes OUTDIR/lcm-spy.png, OUTDIR/lcm-spy.log (lcm-spy's output: "Found N LCM types"),
# OUTDIR/spy-counts.txt (the viewer's table: "CHANNEL received N undecodable M type T"),
# OUTDIR/spy-check.lcm (+ the logger's stats on stderr). Exits with CMD's status, or 1 when the
# viewer could not be started.
#
# As root it runs in a private network namespace (unshare -n, lo up with a multicast route), so
# the check neither needs nor changes the host's routes and no other LCM traffic on the machine
# gets in. SPY_ISOLATE=0 runs in the current namespace (the route must be there: lcm-route.sh).
# Environment: TELEM_JAR, SPY_SHOT_FILE and SPY_SHOT_BYTES (the screenshot waits, polling every
# 0.2 s, until that file, e.g. the run's log, holds more than that many bytes: at most
# SPY_SHOT_WAIT_S [180] seconds and never past CMD's end; data, never run as shell text),
# SPY_SHOT_AFTER (seconds after that, default 2), SPY_SHOT_SETTLE_S (seconds between placing
# the decoded views and the screenshot, default 1: a loaded machine repaints late),
# SPY_OPEN (channels whose decoded view is opened, default "HC_CONTROLLER HC_TRUTH"),
# SPY_CHANNELS (every channel CMD publishes, default "HC_BUS HC_CONTROLLER HC_TRUTH": lcm-spy
# lists them sorted, which is how a row is found on the screen).
set -uo pipefail
(($# >= 2)) || { echo "usage: spy-check.sh OUTDIR CMD [ARGS...]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
if [[ ${SPY_ISOLATE:-1} == 1 && $(id -u) -eq 0 && -z ${SPY_CHECK_INNER:-} ]]; then
  exec env SPY_CHECK_INNER=1 unshare -n "$here/spy-check.sh" "$@"
fi
out=$1; shift
for v in SPY_SHOT_BYTES SPY_SHOT_WAIT_S SPY_SHOT_SETTLE_S; do
  [[ ${!v:-0} =~ ^[0-9]+$ ]] || { echo "spy-check: $v must be a whole number" >&2; exit 2; }
done
mkdir -p "$out"
for t in Xvfb xdotool import java lcm-logger; do
  command -v $t >/dev/null || { echo "spy-check: $t not found (xvfb xdotool imagemagick default-jre liblcm-bin)" >&2; exit 1; }
done
"$here/lcm-route.sh" ensure || exit 1
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT

: >"$out/.display"
Xvfb -displayfd 4 -screen 0 1280x800x24 -nolisten tcp 4>"$out/.display" >"$out/xvfb.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -s $out/.display ]] && break; sleep 0.1; done
[[ -s $out/.display ]] || { echo "spy-check: Xvfb did not start (see $out/xvfb.log)" >&2; exit 1; }
export DISPLAY=:$(head -n1 "$out/.display")

url=${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}
# The viewer runs niced: on a loaded machine it must not starve the logger, whose log is the
# record of the run (lcm-spy only displays).
# SPY_PROBE (spy.sh): the viewer's channel table (received, undecodable) lands in
# OUTDIR/spy-counts.txt, every 0.2 s.
SPY_PROBE=$out/spy-counts.txt LCM_DEFAULT_URL="$url&recv_buf_size=2097152" nice -n 10 "$here/spy.sh" \
  >"$out/lcm-spy.log" 2>&1 &
pids+=($!)
# Java start-up: lcm-spy scans the class path, then opens its window.
for _ in $(seq 300); do
  grep -qs 'Found [0-9]* LCM types' "$out/lcm-spy.log" && xdotool search --name '^LCM Spy$' >/dev/null 2>&1 && break
  sleep 0.1
done
found=$(grep -o 'Found [0-9]* LCM types' "$out/lcm-spy.log" | head -n1)
[[ -n $found ]] || { echo "spy-check: lcm-spy did not start (see $out/lcm-spy.log)" >&2; exit 1; }
# place WIN X Y W H: move and resize a window, retrying until the X server reports it there
# (Java lays its frames out asynchronously; on a loaded machine a first move can be undone).
place() {
  local g
  for _ in $(seq 25); do
    xdotool windowmove "$1" "$2" "$3" windowsize "$1" "$4" "$5" 2>/dev/null
    sleep 0.2
    g=$(xdotool getwindowgeometry "$1" 2>/dev/null | tr -s ' \n' ' ')
    [[ $g == *"Position: $2,$3 "* && $g == *"Geometry: $4x$5"* ]] && return 0
  done
  echo "spy-check: could not place window $1 ($g)" >&2
  return 1
}
main=$(xdotool search --name '^LCM Spy$' | head -n1)
place "$main" 0 0 1280 160

LCM_DEFAULT_URL=$url "$here/lcm-log.sh" "$out/spy-check.lcm" "$@" &
lg=$!
if [[ -n ${SPY_SHOT_FILE:-} ]]; then
  [[ ${SPY_SHOT_BYTES:-} =~ ^[0-9]{1,15}$ ]] || { echo "spy-check: SPY_SHOT_BYTES must be a byte count" >&2; exit 2; }
  for ((i = 0; i < ${SPY_SHOT_WAIT_S:-180} * 5; i++)); do
    (( $(stat -c %s -- "$SPY_SHOT_FILE" 2>/dev/null || echo 0) > SPY_SHOT_BYTES )) && break
    kill -0 "$lg" 2>/dev/null || { echo "spy-check: CMD ended before SPY_SHOT_FILE held SPY_SHOT_BYTES" >&2; break; }
    sleep 0.2
  done
fi
sleep "${SPY_SHOT_AFTER:-2}"
read -r -a all <<<"$(echo ${SPY_CHANNELS:-HC_BUS HC_CONTROLLER HC_TRUTH} | tr ' ' '\n' | sort | tr '\n' ' ')"
x=0
for ch in ${SPY_OPEN:-HC_CONTROLLER HC_TRUTH}; do
  row=-1
  for i in "${!all[@]}"; do [[ ${all[$i]} == "$ch" ]] && row=$i; done
  ((row >= 0)) || { echo "spy-check: $ch is not in SPY_CHANNELS" >&2; continue; }
  # lcm-spy's table: header 19 px, rows 16 px (Xvfb's default fonts), window at (0, 0).
  xdotool mousemove --window "$main" 60 $((27 + 16 * row)) click --repeat 2 --delay 60 1
  w=""
  for _ in $(seq 100); do w=$(xdotool search --name "^$ch\$" 2>/dev/null | head -n1); [[ -n $w ]] && break; sleep 0.1; done
  if [[ -n $w ]]; then
    place "$w" "$x" 170 640 630
    x=$((x + 640))
  else
    echo "spy-check: the decoded view of $ch did not open" >&2
  fi
done
sleep "${SPY_SHOT_SETTLE_S:-1}"
nice -n 10 import -window root "$out/lcm-spy.png"
echo "spy-check: lcm-spy: $found; screenshot $out/lcm-spy.png" >&2
wait "$lg"
rc=$?
sleep 0.5  # the probe's next write holds the last messages
sed 's/^/spy-check: lcm-spy channel /' "$out/spy-counts.txt" >&2
exit $rc
