#!/usr/bin/env bash
# The lockstep HIL of the paper's contact task inside the vcan runner (natively where the kernel
# has CAN, otherwise the QEMU VM): build/bin/fw-linux against hostsim over a real vcan0, asserting
# the issue's figures (hiltable --check: no bounce, overshoot <= 25 %, settling <= 0.5 s, ss force
# error within max(5 %, 0.05 N) of the eq 8 prediction from the codegen's sampled_dc.toml, no
# deadline miss, lost frame or CRC error) on the default 1e5 N/m surface for
#   lee_yae_example on paper_contact (f_d commanded during the approach, as the paper's task), and
#   lee_yae_high_dc on paper_contact_event (f_d commanded on contact: with f_d in free space its
#     high DC gain drives the tool into the surface at speed, H(0) f_d / Kp ~ 3 cm; see
#     codegen/specs/lee_yae_high_dc.toml);
# the same compensators on other stiffnesses (contact made and kept: no bounce, force settles into
# its 2 % band, no miss/loss/CRC error): lee_yae_example on 1e6 N/m, lee_yae_high_dc on 1e4 and
# 1e6 N/m; and determinism: two lockstep runs of contact_short give the same loop frames (sensor,
# torque, commands) byte for byte in the same order in their candump logs, apart from timestamps
# (the controller's heartbeat and telemetry frames carry wall-clock fields, uptime and loop time,
# and are excluded or compared by ID). Takes 3-6 minutes in the VM.
set -uo pipefail
cd "$(dirname "$0")/../.."
source tests/tools/tap.sh
root=${BUILD:-build}/hil-test
rm -rf "$root"
log=$root.log
mkdir -p "$(dirname "$log")"
BIN=${BIN:-build/bin} hostsim/hil/hil.sh --controller "${HIL_CONTROLLER:-fw}" --out-root "$root" --check \
  paper_contact:lee_yae_example paper_contact_event:lee_yae_high_dc \
  stiffness_1e6:lee_yae_example stiffness_1e4_event:lee_yae_high_dc stiffness_1e6_event:lee_yae_high_dc \
  contact_short:lee_yae_example:a contact_short:lee_yae_example:b >"$log" 2>&1
rc=$?
sed -n '/^run /,$p' "$log"
check "hil.sh ran every run (exit $rc, log $log)" test -f "$root/contact_short-b/summary.json"
# The figures, one check per line hiltable printed for the runs above (contact_short excluded).
n=0
while IFS= read -r line; do
  n=$((n + 1))
  name=${line#* }
  case $line in
    PASS*) pass "$name" ;;
    FAIL*) fail "$name" "outside the issue's bound" ;;
  esac
done < <(grep -E '^(PASS|FAIL) (paper_contact|paper_contact_event|stiffness_1e6|stiffness_1e4_event|stiffness_1e6_event)/' "$log")
((n >= 36)) && pass "figures checked for both designs ($n checks)" || fail "figures checked" "expected >= 36 checks (9 per design on 1e5, 6 per run on 1e4 and 1e6), got $n"
for d in paper_contact paper_contact_event-lee_yae_high_dc; do
  for f in summary.json timeseries.csv bus.log force.png position.png contact_zoom.png; do
    check "$d/$f written" test -s "$root/$d/$f"
  done
done
# Determinism: the loop frames of two runs, timestamps stripped. Command frames (0x080-0x084)
# carry a MAC over the controller's boot epoch, which every start of fw-linux advances: they
# are compared without their CRC and MAC bytes (counter and payload, bytes 1..4).
loop_frames() {
  sed -n -e 's/^([0-9.]*) [^ ]* \(01[01]#\|020#\)/\1/p' \
    -e 's/^([0-9.]*) [^ ]* \(08[0-4]#\)..\(........\).*/\1\2/p' "$1"
}
a=$root/contact_short-a/bus.log b=$root/contact_short-b/bus.log
if [[ -s $a && -s $b ]]; then
  na=$(loop_frames "$a" | wc -l)
  expect_eq "loop frames of two identical lockstep runs: same count" "$na" "$(loop_frames "$b" | wc -l)"
  d=$(diff <(loop_frames "$a") <(loop_frames "$b") | grep -c '^[<>]')
  expect_eq "loop frames of two identical lockstep runs: identical bytes and order ($na frames)" 0 "$d"
  ((na >= 3000)) && pass "determinism compared a full run ($na loop frames)" || fail "determinism run length" "only $na loop frames"
  # Telemetry frames (0x110-0x113, every 20 steps) carry the controller's measured loop time, so
  # they are compared by ID sequence only; heartbeats (0x100) also come from the controller's
  # idle path on wall time and carry its uptime: not compared.
  ids() { sed -n 's/^([0-9.]*) [^ ]* \(11[0-9a-fA-F]\)#.*/\1/p' "$1"; }
  expect_eq "telemetry frames: same IDs in the same order ($(ids "$a" | wc -l) frames)" "$(ids "$a" | md5sum)" "$(ids "$b" | md5sum)"
else
  fail "determinism" "bus logs missing"
fi
finish
