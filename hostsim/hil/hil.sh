#!/usr/bin/env bash
# hil.sh: HIL runs of the firmware (build/bin/fw-linux) against hostsim over a real vcan0,
# through tests/vm/with-vcan (natively where the kernel has CAN, otherwise in the QEMU VM),
# then plots (gnuplot) and one side-by-side summary table. `make hil` and `make hil-demo` call
# it after building everything.
#
#   hil.sh [options] SCENARIO[:DESIGN[:TAG]]...
#     SCENARIO   a name in hostsim/scenarios/ (paper_contact, stiffness_1e4, ...)
#     DESIGN     a design name (default: the scenario's `design`)
#     TAG        appended to the output folder (repeated runs of one scenario)
#   --demo              the paper's scenario for lee_yae_example, lee_yae_high_dc and
#                       impedance_baseline, the stiffness sweep (1e4, 1e6) for both designs, and
#                       paper_contact_event (force commanded on contact) for both designs
#   --check             also check the issue's figures (hiltable --check); exit 1 on a failure
#   --mode M            lockstep (default) | realtime
#   --controller C      fw (default) | double (hostsim's TEST DOUBLE, for checking the scripts)
#   --out-root DIR      [build/hil]
# Output per run: DIR/<scenario>/ (DIR/<scenario>-<design>/ when the design is not the
# scenario's own): summary.json, timeseries.csv, bus.log, run.lcm, force.png, position.png,
# contact_zoom.png.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
cd "$repo"
bin=${BIN:-build/bin}
mode=lockstep kind=fw root=build/hil check=0 specs=()
while (($#)); do
  case $1 in
    --demo) specs+=(paper_contact:lee_yae_example paper_contact:lee_yae_high_dc
                    paper_contact:impedance_baseline stiffness_1e4:lee_yae_example
                    stiffness_1e6:lee_yae_example stiffness_1e4:lee_yae_high_dc
                    stiffness_1e6:lee_yae_high_dc paper_contact_event:lee_yae_example
                    paper_contact_event:lee_yae_high_dc); shift ;;
    --check) check=1; shift ;;
    --mode) mode=$2; shift 2 ;;
    --controller) kind=$2; shift 2 ;;
    --out-root) root=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    -*) echo "hil.sh: unknown option $1" >&2; exit 2 ;;
    *) specs+=("$1"); shift ;;
  esac
done
((${#specs[@]})) || specs=(paper_contact)
[[ $mode == lockstep || $mode == realtime ]] || { echo "hil.sh: --mode lockstep|realtime" >&2; exit 2; }
need=("$bin/hostsim" "$bin/hiltable")
[[ $kind == fw ]] && need+=("$bin/fw-linux")
[[ $kind == double ]] && need+=("${CTL_DOUBLE:-build/tests/hostsim/ctl_double}")
for b in "${need[@]}"; do
  [[ -x $b ]] || { echo "hil.sh: $b is missing (build it: make all)" >&2; exit 1; }
done

runs=() outs=()
for s in "${specs[@]}"; do
  IFS=: read -r scen design tag <<<"$s"
  file=hostsim/scenarios/$scen.toml
  [[ -f $file ]] || { echo "hil.sh: no scenario $file" >&2; exit 1; }
  own=$(sed -n 's/^design *= *"\(.*\)".*/\1/p' "$file" | head -n 1)
  if [[ -z $own ]]; then  # from a base file
    base=$(sed -n 's/^base *= *"\(.*\)".*/\1/p' "$file" | head -n 1)
    [[ -n $base ]] && own=$(sed -n 's/^design *= *"\(.*\)".*/\1/p' "hostsim/scenarios/$base" | head -n 1)
  fi
  design=${design:-${own:-lee_yae_example}}
  if [[ $kind == fw && ! -f build/gen/$design/sampled_dc.toml ]]; then
    echo "hil.sh: build/gen/$design/sampled_dc.toml is missing (make gen): no eq 8 prediction" >&2
  fi
  out=$root/$scen
  [[ $design == "$own" || ( -z $own && $design == lee_yae_example ) ]] || out=$root/$scen-$design
  [[ -z ${tag:-} ]] || out=$out-$tag
  runs+=("$out:$file:$design")
  outs+=("$out")
done

t0=$(date +%s)
# One vCPU: lockstep is a ping-pong between two processes, and cross-vCPU wake-ups under TCG
# cost more than they save (1 s of the contact scenario: 11 s wall with 1 vCPU, 30 s with 2).
set +e
WITH_VCAN_SMP=${WITH_VCAN_SMP:-1} tests/vm/with-vcan hostsim/hil/hil-inner.sh "$mode" "$kind" "${runs[@]}"
rc=$?
set -e
echo "hil: runs took $(( $(date +%s) - t0 )) s" >&2
for o in "${outs[@]}"; do
  if [[ -f $o/summary.json ]]; then
    hostsim/hil/plot.sh "$o" || echo "hil.sh: plots of $o failed" >&2
  fi
done
sums=()
for o in "${outs[@]}"; do [[ -f $o/summary.json ]] && sums+=("$o/summary.json"); done
((${#sums[@]})) || { echo "hil.sh: no run produced a summary" >&2; exit 1; }
echo
[[ $kind == double ]] && echo "(controller: hostsim's TEST DOUBLE, not the firmware)"
"$bin/hiltable" "${sums[@]}"
echo
echo "outputs: ${outs[*]} (summary.json timeseries.csv bus.log run.lcm *.png)"
if ((check)); then
  echo
  # The issue's figures are asserted for the designed compensators; the impedance baseline is
  # the comparison (the paper's claim is that it oscillates on stiff surfaces).
  chk=()
  for f in "${sums[@]}"; do [[ $f == *impedance_baseline* ]] || chk+=("$f"); done
  ((${#chk[@]} == 0)) || "$bin/hiltable" --check "${chk[@]}" || rc=1
fi
exit $rc
