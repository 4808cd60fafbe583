#!/usr/bin/env bash
# hccmd_inner.sh: runs inside tests/vm/with-vcan (vcan0 up). fw-linux-testdesign (the fw-linux
# program over the test design, built with RFC 4493's example key, tests/firmware/test_key.c)
# idles on vcan0 without a plant: commands are still received, authenticated and applied
# (DISARM in DISABLED and a force setpoint are accepted by the core). hccmd sends genuine,
# forged (wrong key), replayed (a captured frame re-sent), stale (an old FV, freshly signed) and
# out-of-window (FV far ahead) commands; fw-linux's counters at exit and its CMD_FV reports
# must show each one where it belongs, and the genuine ones accepted. Then fw-linux restarts
# (the next boot epoch from the same --epoch-file): the captured frames of the first boot and a
# command freshly signed for the old epoch are refused as forged, hccmd follows the new epoch.
set -uo pipefail
source tests/tools/tap.sh
BIN=${BIN:-build/bin}
hccmd=$BIN/hccmd
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
key=$tmp/test.key
printf '\053\176\025\026\050\256\322\246\253\367\025\210\011\317\117\074' >"$key"
printf '0123456789abcde' >"$tmp/short.key"

"$(dirname "$BIN")/tests/firmware/fw-linux-testdesign" --if vcan0 --design test_gain \
  --epoch-file "$tmp/state/boot_epoch" >"$tmp/fw.out" 2>"$tmp/fw.err" &
fw=$!

out=$("$hccmd" --if vcan0 status --wait-s 10 2>&1)
check "the controller reports every command ID's freshness" grep -q '^CMD_FZ_D last_fv 0$' <<<"$out"
check "the heartbeat says protocol 5" grep -q 'protocol 5' <<<"$out"
check "without a key the reports are not verified, and it says so" grep -q '^reports: not verified' <<<"$out"
check "the first start is boot epoch 1" grep -q '^boot epoch 1$' <<<"$out"

run() { "$hccmd" --if vcan0 --wait-s 5 "$@" 2>&1 | tee -a "$tmp/printed"; }
out=$(run --key-file "$key" --bus-log "$tmp/capture.log" disarm)
expect_eq "genuine DISARM: sent with the reported FV + 1" "sent CMD_MODE disarm epoch 1 fv 1" "$out"
out=$(run --key-file "$key" setpoint fz -5 --ramp-s 0.5)
expect_eq "genuine force setpoint" "sent CMD_FZ_D -5 N ramp 0.5 s epoch 1 fv 1" "$out"
out=$(run --key-file "$key" --forge disarm)
expect_eq "forged DISARM sent (wrong key, next FV)" "sent CMD_MODE disarm epoch 1 fv 2 (forged: wrong key)" "$out"
out=$(run --replay "$tmp/capture.log")
expect_eq "the captured DISARM replayed" "replayed CMD_MODE counter 1" "$out"
out=$(run --key-file "$key" --fv 1 setpoint fz -7)
expect_eq "stale setpoint: old FV 1, new value, correctly signed" "sent CMD_FZ_D -7 N ramp 0 s epoch 1 fv 1" "$out"
out=$(run --key-file "$key" --fv 40 disarm)
expect_eq "FV 40: beyond the window of 16" "sent CMD_MODE disarm epoch 1 fv 40" "$out"
out=$(run --key-file "$key" disarm)
expect_eq "the next genuine DISARM resumes at FV 2 (rejections moved nothing)" "sent CMD_MODE disarm epoch 1 fv 2" "$out"

out=$("$hccmd" --if vcan0 --key-file "$key" status --wait-s 10 2>&1)
check "with the key every report verifies" grep -q '^reports: 0 with a wrong MAC ignored$' <<<"$out"
check "CMD_FV reports the rejections: forged 2 stale 2" grep -q '^rejected: forged 2 stale 2$' <<<"$out"
check "SECURITY: 4 failed verifications (3 of CMD_MODE) are within the budget: no lockout" \
  grep -q '^security: event 0 locked 0x00 lockouts 0 locked_out 0$' <<<"$out"
check "CMD_FV reports CMD_MODE at FV 2, CMD_FZ_D at 1" \
  bash -c 'grep -q "^CMD_MODE last_fv 2$" <<<"$1" && grep -q "^CMD_FZ_D last_fv 1$" <<<"$1"' _ "$out"

kill -TERM "$fw"
wait "$fw"
fwrc=$?
expect_eq "fw-linux ends cleanly on SIGTERM" 0 "$fwrc"
line=$(grep -o 'cmds [0-9]* cmds_rejected [0-9]* cmds_forged [0-9]* cmds_stale [0-9]* cmds_throttled [0-9]*' "$tmp/fw.out")
expect_eq "fw-linux: 3 accepted, 2 forged (wrong key, out of window), 2 stale (replay, old FV)" \
  "cmds 3 cmds_rejected 0 cmds_forged 2 cmds_stale 2 cmds_throttled 0" "$line"
check "fw-linux: the rejected commands left it DISABLED without a fault" grep -q '^fw-linux: mode 0 fault 0' "$tmp/fw.out"

# the restart: boot epoch 2 from the same file
"$(dirname "$BIN")/tests/firmware/fw-linux-testdesign" --if vcan0 --design test_gain \
  --epoch-file "$tmp/state/boot_epoch" >"$tmp/fw2.out" 2>"$tmp/fw2.err" &
fw=$!
check "fw-linux restarted at boot epoch 2" bash -c 'for i in $(seq 50); do grep -q "boot epoch 2 (stored)" "$1" && exit 0; sleep 0.1; done; exit 1' _ "$tmp/fw2.err"
out=$(run --replay "$tmp/capture.log")
expect_eq "the first boot's DISARM replayed after the restart" "replayed CMD_MODE counter 1" "$out"
out=$(run --key-file "$key" --epoch 1 disarm)
expect_eq "a DISARM freshly signed for the old epoch" "sent CMD_MODE disarm epoch 1 fv 1" "$out"
out=$(run --key-file "$key" disarm)
expect_eq "hccmd follows the new epoch, FV 1 again" "sent CMD_MODE disarm epoch 2 fv 1" "$out"
kill -TERM "$fw"
wait "$fw"
line=$(grep -o 'cmds [0-9]* cmds_rejected [0-9]* cmds_forged [0-9]* cmds_stale [0-9]*' "$tmp/fw2.out")
expect_eq "after the restart: the old boot's frames forged, the new epoch's accepted" \
  "cmds 1 cmds_rejected 0 cmds_forged 2 cmds_stale 0" "$line"

# errors: clear messages, non-zero exits, the key never printed
out=$("$hccmd" --if vcan0 --key-file "$tmp/short.key" disarm 2>&1); rc=$?
check "a 15-byte key file is refused by name" bash -c '(( $1 == 1 )) && grep -q "short.key.*shorter than 16 bytes" <<<"$2"' _ "$rc" "$out"
out=$("$hccmd" --if vcan0 --key-file "$tmp/none.key" --fv 3 disarm 2>&1); rc=$?
check "a missing key file is refused by name" bash -c '(( $1 == 1 )) && grep -q "none.key.*cannot open" <<<"$2"' _ "$rc" "$out"
out=$("$hccmd" --if vcan0 --key-file "$key" --wait-s 0.3 disarm 2>&1); rc=$?
check "no controller: no CMD_FV report, says so" bash -c '(( $1 == 1 )) && grep -q "no CMD_FV report of the boot epoch" <<<"$2"' _ "$rc" "$out"
out=$("$hccmd" --if vcan0 --key-file "$key" --fv 3 setpoint y 1 2>&1); rc=$?
check "an unknown axis is refused" bash -c '(( $1 == 1 )) && grep -q "axis .y." <<<"$2"' _ "$rc" "$out"
out=$("$hccmd" --if nosuch0 status 2>&1); rc=$?
check "a missing interface is named" bash -c '(( $1 == 1 )) && grep -q "no CAN interface nosuch0" <<<"$2"' _ "$rc" "$out"
"$hccmd" --if vcan0 2>/dev/null; rc=$?
expect_eq "no command: usage error" 2 "$rc"
hex=$(od -An -tx1 "$key" | tr -d ' \n')
check "nothing hccmd printed holds the key" bash -c '[[ -s $2 ]] && ! grep -qi "$1" "$2"' _ "$hex" "$tmp/printed"
finish
