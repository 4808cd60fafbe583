#!/usr/bin/env bash
# Tests of tests/vm/with-vcan, the runner that gives a command a real vcan0 (natively or in a
# QEMU VM). Shell suite: prints the cmocka/GoogleTest-style summary through tests/tools/tap.sh.
#
# What is checked, against facts that do not come from the runner itself:
#   - a cansend/candump round trip on vcan0 inside (candump prints the frame cansend sent);
#   - exit status: `false` gives 1, `exit 7` gives 7;
#   - stdout and stderr arrive separated and complete (20000 lines), with no kernel console;
#   - stdout streams while the command runs (the command waits for a file the test creates only
#     after it has seen the command's first line);
#   - the working directory (with a space in it) and an environment variable with quotes, a $,
#     a backslash and a newline arrive unchanged; the guest has the --smp CPUs;
#   - the multicast route 224.0.0.0/4 dev lo exists inside, and a UDP datagram sent to
#     239.255.76.67 (LCM's group) comes back to a socket that joined the group;
#   - failures are loud: no command/bad option (2), missing QEMU, busybox, kernel package or
#     module (125 and the reason), the overall timeout (124 and "TIMEOUT"), native mode on a
#     host without vcan (125 and the exact commands), concurrent runs do not collide (the three
#     VM runs run at the same time).
# Nothing inside the VM depends on a wall-clock deadline: waits are bounded by loop counts.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
source tests/tools/tap.sh

wv=$PWD/tests/vm/with-vcan
export WITH_VCAN_DIR=${WITH_VCAN_DIR:-$PWD/build/vm}
mkdir -p "$WITH_VCAN_DIR"
work=$(mktemp -d "$WITH_VCAN_DIR/test.XXXXXX")
trap 'rm -rf "$work"' EXIT
unset WITH_VCAN_MODE WITH_VCAN_KEEP WITH_VCAN_VERBOSE WITH_VCAN_IFS WITH_VCAN_TMP WITH_VCAN_SMP

contains() { grep -qF -- "$2" "$1" 2>/dev/null; }   # contains FILE TEXT

# --- usage and loud failures, no VM needed -----------------------------------------------------
"$wv" >/dev/null 2>"$work/e"; expect_eq "no command is a usage error" 2 $?
"$wv" --mode bogus true >/dev/null 2>"$work/e"; expect_eq "bad --mode is a usage error" 2 $?
check "bad --mode names the mode" contains "$work/e" "not 'bogus'"
"$wv" --timeout 0 true >/dev/null 2>"$work/e"; expect_eq "--timeout 0 is a usage error" 2 $?

WITH_VCAN_QEMU=/nonexistent/qemu-system-x86_64 "$wv" --mode vm true >/dev/null 2>"$work/e"
expect_eq "missing QEMU gives 125" 125 $?
check "missing QEMU names the package" contains "$work/e" "install qemu-system-x86"

kcache=$(ls -d "$WITH_VCAN_DIR"/kernel/*/ 2>/dev/null | sort -V | tail -n1)
kcache=${kcache%/}
VM_KERNEL_PKG=linux-image-0.0.0-none-amd64 WITH_VCAN_DIR=$work/nokernel "$wv" --mode vm true >/dev/null 2>"$work/e"
expect_eq "missing kernel package gives 125" 125 $?
check "missing kernel package is named" contains "$work/e" "apt-get download linux-image-0.0.0-none-amd64 failed"

if [[ -n $kcache && -f $kcache/vmlinuz ]]; then
  kv=$(basename "$kcache")
  # A kernel cache that lacks vcan.ko.
  mkdir -p "$work/nomod/kernel/$kv"
  ln -s "$kcache/vmlinuz" "$work/nomod/kernel/$kv/vmlinuz"
  cp "$kcache/config" "$work/nomod/kernel/$kv/config"
  : >"$work/nomod/kernel/$kv/vmlinux.none"
  cp -r "$kcache/modules" "$work/nomod/kernel/$kv/modules"
  find "$work/nomod/kernel/$kv/modules" -name 'vcan.ko*' -delete
  WITH_VCAN_DIR=$work/nomod "$wv" --mode vm true >/dev/null 2>"$work/e"
  expect_eq "missing module gives 125" 125 $?
  check "missing module is named" contains "$work/e" "module 'vcan' not found"
  # A cache with the kernel but no busybox to build the initramfs from.
  mkdir -p "$work/nobb/kernel"
  ln -s "$kcache" "$work/nobb/kernel/$kv"
  WITH_VCAN_BUSYBOX=/nonexistent/busybox WITH_VCAN_DIR=$work/nobb "$wv" --mode vm true >/dev/null 2>"$work/e"
  expect_eq "missing busybox gives 125" 125 $?
  check "missing busybox names the package" contains "$work/e" "install busybox-static"
else
  fail "kernel cache present" "no kernel under $WITH_VCAN_DIR/kernel (make vm-image builds it)"
fi

# --- the command run in the VM (and natively where the host has vcan) ---------------------------
cwd="$work/dir with space"
mkdir -p "$cwd"
flag=$work/flag
var=$'it\'s a "test" with $HOME, a \\ and\na second line'
cat >"$work/a.sh" <<'EOF'
# Runs inside with-vcan. $1: the flag file to wait for; $2: folder for results.
flag=$1 out=$2
echo STREAM-MARK
n=0
while [ ! -e "$flag" ] && [ $n -lt 6000 ]; do sleep 0.1; n=$((n + 1)); done
[ -e "$flag" ] && echo flag-seen
echo "cwd=$(pwd)"
printf '%s' "$HC_VM_TEST_VAR" >"$out/var"
echo "nproc=$(nproc)"
# CAN round trip: candump waits for one frame; cansend repeats until candump has printed it
# (candump may not be listening yet when the first frame goes out).
candump -n 1 vcan0 >"$out/candump" &
i=0
while [ ! -s "$out/candump" ] && [ $i -lt 3000 ]; do
  cansend vcan0 123#11223344
  sleep 0.1
  i=$((i + 1))
done
wait
echo "mroute=$(ip -4 route show exact 224.0.0.0/4)"
if command -v python3 >/dev/null; then
  python3 - "$out/mcast" <<'PY'
import socket, struct, sys
grp, port = "239.255.76.67", 7667
r = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
r.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
r.bind(("", port))
r.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
             struct.pack("4s4s", socket.inet_aton(grp), socket.inet_aton("0.0.0.0")))
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
s.sendto(b"hc-mcast-probe", (grp, port))
r.settimeout(30.0)  # only guards a lost datagram; normal delivery is immediate
data, _ = r.recvfrom(64)
open(sys.argv[1], "w").write(data.decode())
PY
else
  ip route get 239.255.76.67 >"$out/mcast"
fi
echo to-stderr >&2
seq 1 20000
exit 7
EOF

# Build (or find cached) the kernel and initramfs first, so the runs below only boot.
tests/vm/build-image.sh "$WITH_VCAN_DIR" >/dev/null 2>"$work/e"
expect_eq "kernel and initramfs are ready" 0 $?

# Three VM runs at once: they must not collide. (Each boot costs 6-10 CPU-seconds, so the script
# run checks many things in one boot.)
(cd "$cwd" && HC_VM_TEST_VAR=$var "$wv" --mode vm --smp 2 --timeout 900 bash "$work/a.sh" "$flag" "$work" \
  >"$work/a.out" 2>"$work/a.err"; echo $? >"$work/a.rc") &
pa=$!
"$wv" --mode vm --smp 1 --timeout 900 false >"$work/c.out" 2>"$work/c.err" &
pc=$!
"$wv" --mode vm --smp 1 --timeout 2 sleep 100000 >"$work/d.out" 2>"$work/d.err" &
pd=$!

# Streaming: the command waits for $flag, which is created only once its first line is here.
n=0
while ! contains "$work/a.out" STREAM-MARK && kill -0 "$pa" 2>/dev/null && ((n < 1800)); do
  sleep 0.5; n=$((n + 1))
done
if contains "$work/a.out" STREAM-MARK; then pass "stdout streams while the command runs"
else fail "stdout streams while the command runs" "no STREAM-MARK in stdout while the command waited"; fi
touch "$flag"

wait "$pc"; expect_eq "false gives 1" 1 $?
wait "$pd"; expect_eq "the overall timeout gives 124" 124 $?
check "the timeout says TIMEOUT" contains "$work/d.err" "TIMEOUT"
kept=$(sed -n 's/^with-vcan: run folder kept: //p' "$work/d.err" | tail -n1)
check "the timed-out run keeps its folder with the console log" test -f "$kept/console.log"
[[ $kept == "$WITH_VCAN_DIR"/run/* ]] && rm -rf "$kept"
wait "$pa"
expect_eq "exit 7 gives 7" 7 "$(cat "$work/a.rc")"
expect_eq "false prints nothing" "" "$(cat "$work/c.out" "$work/c.err")"
expect_eq "stdout lines of the script" \
  "STREAM-MARK|flag-seen|cwd=$cwd|nproc=2|mroute=224.0.0.0/4 dev lo scope link " \
  "$(head -n5 "$work/a.out" | paste -sd'|')"
expect_eq "stdout complete (5 + 20000 lines, last 20000)" "20005 20000" \
  "$(wc -l <"$work/a.out") $(tail -n1 "$work/a.out")"
expect_eq "stderr is exactly the command's" "to-stderr" "$(cat "$work/a.err")"
expect_eq "environment variable arrives unchanged" "$var" "$(cat "$work/var" 2>/dev/null)"
expect_eq "candump shows the frame cansend sent" "  vcan0  123   [4]  11 22 33 44" \
  "$(cat "$work/candump" 2>/dev/null)"
if command -v python3 >/dev/null; then
  expect_eq "UDP multicast to 239.255.76.67 loops back" "hc-mcast-probe" "$(cat "$work/mcast" 2>/dev/null)"
else
  check "239.255.76.67 routes via lo" contains "$work/mcast" "dev lo"
fi

# --- native mode --------------------------------------------------------------------------------
if ip link show dev vcan0 >/dev/null 2>&1 || { [[ $(id -u) -eq 0 ]] && modprobe -n -q vcan 2>/dev/null; }; then
  touch "$flag"; rm -f "$work/candump" "$work/var"
  (cd "$cwd" && HC_VM_TEST_VAR=$var "$wv" --mode native bash "$work/a.sh" "$flag" "$work" >"$work/n.out" 2>"$work/n.err")
  expect_eq "native: the script's exit 7 gives 7" 7 $?
  expect_eq "native: candump shows the frame cansend sent" "  vcan0  123   [4]  11 22 33 44" \
    "$(cat "$work/candump" 2>/dev/null)"
  check "native: multicast route on lo" contains "$work/n.out" "mroute=224.0.0.0/4 dev lo"
  "$wv" --mode native true; expect_eq "native: true gives 0" 0 $?
else
  "$wv" --mode native true >/dev/null 2>"$work/e"
  expect_eq "native mode without vcan gives 125" 125 $?
  check "native mode without vcan names the command" contains "$work/e" "ip link add dev vcan0 type vcan"
  if command -v setpriv >/dev/null; then
    setpriv --reuid 65534 --regid 65534 --clear-groups "$wv" --mode native true >/dev/null 2>"$work/e"
    expect_eq "native mode as non-root without vcan gives 125" 125 $?
    check "non-root: prints the sudo command" contains "$work/e" "sudo modprobe vcan && sudo ip link add dev vcan0 type vcan"
  fi
fi

finish
