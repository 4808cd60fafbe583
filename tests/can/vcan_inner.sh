#!/usr/bin/env bash
# vcan_inner.sh: runs inside tests/vm/with-vcan (a real vcan0): our SocketCAN link and candump
# logger against can-utils' cansend, candump, canplayer and cangen.
set -uo pipefail
BIN=${BIN:-build/bin}
P=$(dirname "$BIN")/tests/can/vcan_probe
source tests/tools/tap.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ifc=vcan0

T="timeout 60"   # no step may hang the suite
wait_ready() { for _ in $(seq 1500); do grep -q ready "$1" 2>/dev/null && return 0; sleep 0.02; done; return 1; }
# candump prints nothing when it is listening: wait until it holds its CAN socket, then a bit
wait_socket() {
  for _ in $(seq 1500); do
    for p in "$1" $(pgrep -P "$1"); do   # $1 is timeout(1); candump is its child
      ls -l /proc/"$p"/fd 2>/dev/null | grep -q 'socket:' && { sleep 0.3; return 0; }
    done
    sleep 0.02
  done
  return 1
}

# 1. receive from cansend, with kernel filters: only 010 and 020 pass
$T "$P" recv $ifc 10000 3 010 020 > "$tmp/recv" &
pid=$!
wait_ready "$tmp/recv"
cansend $ifc 010#19056A180CFED204
cansend $ifc 555#01                  # filtered out
cansend $ifc 12345678#02             # extended: filtered out
cansend $ifc 020#93532C0160F012
cansend $ifc 010#
wait $pid
frames=$(grep '^(' "$tmp/recv" | cut -d' ' -f2-)
expect_eq "link receives what cansend sent, filtered" "$ifc 010#19056A180CFED204
$ifc 020#93532C0160F012
$ifc 010#" "$frames"
check "kernel receive timestamps are wall-clock" bash -c "! grep -q timestamp '$tmp/recv'"
check "stats: 3 frames" grep -q '^stats rx=3 drops=0' "$tmp/recv"

# 2. send: candump sees exactly our bytes
$T candump -L -n 2 $ifc > "$tmp/dump" &
pid=$!
wait_socket $pid
out=$("$P" send $ifc 011#5205DECCFA0018FC 7FF#)
wait $pid
expect_eq "candump sees what the link sent" "$ifc 011#5205DECCFA0018FC
$ifc 7FF#" "$(cut -d' ' -f2- "$tmp/dump")"
expect_eq "send returned 0 twice" 2 "$(grep -c '^send 0$' <<<"$out")"

# 3. the logger's file replays with canplayer and matches candump's view
$T "$P" log $ifc "$tmp/our.log" 10000 3 > "$tmp/logout" &
pid=$!
wait_ready "$tmp/logout"
cansend $ifc 100#81192A0115CD5B07
cansend $ifc 110#08803E000CFE0F
cansend $ifc 112#36C412F0FF0F
wait $pid
check "logger wrote 3 lines" test "$(wc -l < "$tmp/our.log")" -eq 3
check "logger lines are candump -L lines" grep -qE '^\([0-9]{10}\.[0-9]{6}\) vcan0 100#81192A0115CD5B07$' "$tmp/our.log"
$T candump -L -n 3 $ifc > "$tmp/replayed" &
pid=$!
wait_socket $pid
canplayer -t -g 1 -I "$tmp/our.log"   # -t: ignore the log times, 1 ms apart
wait $pid
expect_eq "canplayer replays our log" "$(cut -d' ' -f2- "$tmp/our.log")" "$(cut -d' ' -f2- "$tmp/replayed")"

# 4. kernel drops are counted (SO_RXQ_OVFL): flood a socket with a tiny receive buffer. The
# kernel reports its drop total with the next frame it queues, so a 7FF# sentinel follows.
rm -f "$tmp/ready" "$tmp/go"
$T "$P" flood $ifc "$tmp/ready" "$tmp/go" 1 > "$tmp/flood" &
pid=$!
for _ in $(seq 1500); do [[ -e $tmp/ready ]] && break; sleep 0.02; done
cangen $ifc -g 0 -n 500 -I 010 -L 8 -D i
touch "$tmp/go"
sleep 1
cansend $ifc 7FF#
wait $pid
rx=$(sed -n 's/^stats rx=\([0-9]*\) drops=\([0-9]*\).*/\1/p' "$tmp/flood")
drops=$(sed -n 's/^stats rx=\([0-9]*\) drops=\([0-9]*\).*/\2/p' "$tmp/flood")
check "some frames dropped by the kernel ($rx received, $drops dropped)" test "${drops:-0}" -gt 0
expect_eq "received + dropped = 500 sent + the sentinel" 501 $(( ${rx:-0} + ${drops:-0} ))

# 5. interface down: send reports -ENETDOWN, counted; missing interface: -ENODEV
ip link set $ifc down
out=$("$P" send $ifc 010#00)
ip link set $ifc up
expect_eq "send on a down interface is -ENETDOWN" "send -100" "$(grep '^send' <<<"$out")"
check "tx_down counted" grep -q 'tx_down=1' <<<"$out"
$T "$P" recv $ifc 30000 1 > "$tmp/down" &
pid=$!
wait_ready "$tmp/down"
sleep 0.3
ip link set $ifc down
wait $pid
ip link set $ifc up
expect_eq "a receiver sees the interface go down as -ENETDOWN" "recv -100" "$(grep '^recv' "$tmp/down")"
out=$("$P" send vcan9 010#00)
expect_eq "missing interface is -ENODEV" "open -19 (No such device)" "$out"
finish
