#!/usr/bin/env bash
# test_tools.sh: candbc, candecode and canbudget from the outside. Expected values are worked
# out by hand: frame lengths from the worst-case stuffing formula (8n + 47 + floor((34+8n-1)/4):
# 135 bits for 8 bytes, 125 for 7, 115 for 6), golden frames from tests/can/test_proto.c.
set -uo pipefail
BIN=${BIN:-build/bin}
source tests/tools/tap.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- canbudget ---
out=$("$BIN/canbudget")
expect_eq "canbudget exit 0 at 1 kHz" 0 $?
check "8-byte SENSOR_1 is 135 bits" grep -q '^| 0x010 | SENSOR_1  *|   8 |  135 |' <<<"$out"
check "7-byte TORQUE is 125 bits" grep -q '^| 0x020 | TORQUE  *|   7 |  125 |' <<<"$out"
check "6-byte TELEM_COMP is 115 bits" grep -q '^| 0x112 | TELEM_COMP  *|   6 |  115 |' <<<"$out"
# control cycle: 135 + 135 + 125 = 395 bits; at 1 kHz and 1 Mbit/s 39.50 %; 1e6 / 395 = 2531.6
check "cycle 395 bits, 39.50 %" grep -q '395 bits = 395.0 us .* = 39.50 % of the bus at 1000 Hz (target <= 40 %: met)' <<<"$out"
check "max loop rate 2531 Hz" grep -q 'Maximum loop rate: 2531 Hz' <<<"$out"
# 40 % of 1e6 / 395 = 1012.6
check "1012 Hz at the 40 % target" grep -q '1012 Hz at the 40 % target' <<<"$out"
# heartbeat 135 bits at 10 Hz = 1350 bit/s
check "heartbeat 1350 bit/s" grep -q '^| 0x100 | HEARTBEAT  *|   8 |  135 |        10 |    1350 |' <<<"$out"
"$BIN/canbudget" --rate 1100 >/dev/null
expect_eq "1.1 kHz misses the 40 % target: exit 1" 1 $?
out=$("$BIN/canbudget" --rate 500 --bitrate 500000)
check "500 kbit/s at 500 Hz is 39.50 % too" grep -q '= 39.50 % of the bus at 500 Hz' <<<"$out"
err=$("$BIN/canbudget" --rate x 2>&1 >/dev/null)
expect_eq "bad --rate: usage error, exit 2" 2 $?
check "bad --rate: message names the flag" grep -q "canbudget: --rate: expected a loop rate \[Hz\] in \[1, 100000\], got 'x'" <<<"$err"

# --- candbc ---
"$BIN/candbc" -o "$tmp/a.dbc" && "$BIN/candbc" > "$tmp/b.dbc"
check "candbc -o and stdout agree" cmp -s "$tmp/a.dbc" "$tmp/b.dbc"
"$BIN/candbc" > "$tmp/c.dbc"
check "candbc is deterministic" cmp -s "$tmp/a.dbc" "$tmp/c.dbc"
check "candbc banner" grep -q '^CM_ "GENERATED FILE, do not edit. Tool: candbc' "$tmp/a.dbc"
check "no time stamp in the DBC" bash -c "! grep -qE '20[0-9]{2}-[0-9]{2}-[0-9]{2}|[0-9]{2}:[0-9]{2}:[0-9]{2}' '$tmp/a.dbc'"
"$BIN/candbc" --bogus 2>/dev/null
expect_eq "candbc bad argument: usage error, exit 2" 2 $?

# --- candecode ---
cat > "$tmp/run.log" <<'LOG'
(1700000000.000001) vcan0 010#19056A180CFED204
(1700000000.000002) vcan0 011#5205DECCFA0018FC
this is not a candump line
(1700000000.000003) vcan0 020#93532C0160F012
(1700000000.000004) vcan0 020#93532C0160F012
(1700000000.001003) vcan0 020#93532C0160F013
(1700000000.001004) vcan0 555#00
(1700000000.001005) vcan0 12345678#00
(1700000000.002000) vcan0 010#19056A180CFED205
LOG
out=$("$BIN/candecode" -m SENSOR_1 "$tmp/run.log" 2>"$tmp/err")
expect_eq "candecode exit 1 when a line is malformed" 1 $?
expect_eq "SENSOR_1 CSV" "t_s,iface,seq,q1_rad,q1dot_rad_per_s,fx_N,e2e
1700000000.000001,vcan0,5,1,-0.5,12.34,ok
1700000000.002000,vcan0,,,,,CRC mismatch" "$out"
check "bad line reported with its number" grep -q "candecode: $tmp/run.log:3: malformed candump line, skipped" "$tmp/err"
check "summary counts" grep -q "9 lines, 6 frames of ours on 1 interface(s), 1 other IDs, 1 extended/RTR/error frames, 1 bad lines, 3 frames failing E2E" "$tmp/err"
out=$("$BIN/candecode" -m TORQUE < "$tmp/run.log" 2>/dev/null)
# tau1 = 300 * 0.005 = 1.5, tau2 = -4000 * 0.005 = -20, mode 2, saturated 1; the second copy
# repeats seq 3; the third changed byte 6 (mode 3) but kept the old CRC
expect_eq "TORQUE CSV from stdin" "t_s,iface,seq,echo_seq,tau1_Nm,tau2_Nm,mode,saturated,fault,e2e
1700000000.000003,vcan0,3,5,1.5,-20,2,1,0,ok
1700000000.000004,vcan0,,,,,,,,repeated counter
1700000000.001003,vcan0,,,,,,,,CRC mismatch" "$out"
mkdir "$tmp/csv"
"$BIN/candecode" -o "$tmp/csv" "$tmp/run.log" 2>/dev/null
check "one CSV per message seen" test -f "$tmp/csv/SENSOR_1.csv" -a -f "$tmp/csv/SENSOR_2.csv" -a -f "$tmp/csv/TORQUE.csv"
expect_eq "SENSOR_2 CSV" "t_s,iface,seq,q2_rad,q2dot_rad_per_s,fz_N,e2e
1700000000.000002,vcan0,5,-2.0944,0.25,-10,ok" "$(cat "$tmp/csv/SENSOR_2.csv")"
err=$("$BIN/candecode" -m NOPE "$tmp/run.log" 2>&1 >/dev/null)
expect_eq "unknown message: usage error, exit 2" 2 $?
check "unknown message named" grep -q "no message named 'NOPE'" <<<"$err"
err=$("$BIN/candecode" -m SENSOR_1 "$tmp/missing.log" 2>&1 >/dev/null)
check "missing file named" grep -q "candecode: $tmp/missing.log: No such file or directory" <<<"$err"
printf '(1700000000.000001) vcan0 010#19056A180CFED204\n' | "$BIN/candecode" -m SENSOR_1 >/dev/null 2>&1
expect_eq "clean log: exit 0" 0 $?
finish
