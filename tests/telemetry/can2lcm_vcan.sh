#!/usr/bin/env bash
# can2lcm_vcan.sh: can2lcm live on a real SocketCAN interface (vcan0 from tests/vm/with-vcan,
# natively or in the VM), with can-utils' canplayer as the independent sender: canplayer
# replays a candump log onto vcan0 while `can2lcm --if vcan0` publishes into an LCM log; the
# HC_CONTROLLER messages must be the same as `can2lcm LOG` gives for the same file (every
# column but the receive times), and no frame may be lost or bad.
set -uo pipefail
cd "$(dirname "$0")/../.."
source tests/tools/tap.sh
B=${BUILD:-build}
BIN=$B/bin
d=$B/telemetry/can2lcm-vcan
rm -rf "$d"; mkdir -p "$d"
"$(dirname "$BIN")/tests/telemetry/make_candump" 300 >"$d/in.log"
expect_eq "test log written" 0 $?
# (the part that needs vcan0 runs inside the runner; paths are the same there)
tests/vm/with-vcan -- bash -c '
  d=$1; BIN=$2
  "$BIN/can2lcm" --if vcan0 --lcm-url "file://$PWD/$d/live.lcm?mode=w" 2>"$d/live.err" & p=$!
  for i in $(seq 100); do grep -q "reading vcan0" "$d/live.err" 2>/dev/null && break; sleep 0.1; done
  # -g 1: one frame per ms; the VM (TCG) runs 10-30x slower than the log'"'"'s 3 kHz of frames
  canplayer -g 1 -I "$d/in.log" vcan0=vcan0
  sleep 1
  kill -INT $p; wait $p' _ "$d" "$BIN" >"$d/vm.txt" 2>&1
expect_eq "can2lcm --if vcan0 with canplayer (runner exit status)" 0 $?
sed 's/^/    /' "$d/live.err" 2>/dev/null | head -20
"$BIN/can2lcm" "$d/in.log" --lcm-url "file://$PWD/$d/file.lcm?mode=w" 2>"$d/file.err"
expect_eq "can2lcm LOG" 0 $?
"$BIN/lcm2csv" -c HC_CONTROLLER "$d/live.lcm" >"$d/live.csv" 2>/dev/null
expect_eq "live log decodes" 0 $?
"$BIN/lcm2csv" -c HC_CONTROLLER "$d/file.lcm" >"$d/file.csv" 2>/dev/null
expect_eq "file log decodes" 0 $?
expect_eq "HC_CONTROLLER messages live" 300 $(($(wc -l <"$d/live.csv") - 1))
# columns: log_utime, utime, then the fields: compare from seq on
if cmp -s <(cut -d, -f3- "$d/live.csv") <(cut -d, -f3- "$d/file.csv"); then
  pass "live and log conversions give the same controller messages"
else
  fail "live and log conversions give the same controller messages" \
    "$(diff <(cut -d, -f3- "$d/live.csv") <(cut -d, -f3- "$d/file.csv") | head -n 4)"
fi
# "can2lcm: 0x020 TORQUE  frames ok lost crc other"
tq=$(awk '$2 == "0x020" { print $4, $5, $6, $7, $8 }' "$d/live.err")
expect_eq "every torque frame received, none lost or bad" "300 300 0 0 0" "$tq"
drops=$(grep -o '[0-9]* dropped by the kernel' "$d/live.err")
expect_eq "no kernel drops" "0 dropped by the kernel" "$drops"
finish
