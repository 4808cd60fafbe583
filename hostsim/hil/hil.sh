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
#                       impedance_baseline; the stiffness sweep (1e4, 1e6) of lee_yae_example;
#                       paper_contact_event (force commanded on contact, the acceptance run of
#                       lee_yae_high_dc) for both designs and its sweep (1e4, 1e6) for lee_yae_high_dc
#   --check             also check the figures (hiltable --check) and every run's telemetry, and
#                       end with "hil: N checks passed, N failed" ("demo: ..." with --demo); exit
#                       1 on any failure. Checked: every designed compensator's run, not the
#                       impedance baseline (the comparison: the paper's claim is that it
#                       oscillates on stiff surfaces) and, with --demo, not lee_yae_high_dc on
#                       paper_contact (its acceptance run is paper_contact_event: in free space
#                       a high-DC design turns f_d into an offset toward the surface,
#                       codegen/specs/README.md)
#   --mode M            lockstep (default) | realtime
#   --controller C      fw (default) | double (hostsim's TEST DOUBLE, for checking the scripts)
#   --out-root DIR      [build/hil]
# HIL_VMS: lockstep runs on that many runners at once (each its own VM and interface) [the CPU
# count, at most 2].
# Live telemetry: while the runs go, hc-lcm-follow (on this host) publishes every run's run.lcm
# as hostsim writes it (in the VM it lands here through 9p) on LCM's multicast, so `make spy`
# in another terminal shows every channel decoded. HIL_LIVE=auto (default) relays when stderr is
# a terminal (someone is watching; test suites and logs get no relay and no route change),
# HIL_LIVE=1 always, HIL_LIVE=0 never; HIL_LIVE_URL
# publishes elsewhere [$LCM_DEFAULT_URL or udpm://239.255.76.67:7667?ttl=0]. The multicast
# route on lo is set when root (lcm-route.sh), else the missing commands are printed.
# Output per run: DIR/<scenario>/ (DIR/<scenario>-<design>/ when the design is not the
# scenario's own): summary.json, timeseries.csv, bus.log, run.lcm, force.png, position.png,
# contact_zoom.png.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
cd "$repo"
bin=${BIN:-build/bin}
mode=lockstep kind=fw root=build/hil check=0 specs=() label=hil unchecked=()
while (($#)); do
  case $1 in
    --demo) specs+=(paper_contact:lee_yae_example paper_contact:lee_yae_high_dc
                    paper_contact:impedance_baseline stiffness_1e4:lee_yae_example
                    stiffness_1e6:lee_yae_example paper_contact_event:lee_yae_example
                    paper_contact_event:lee_yae_high_dc stiffness_1e4_event:lee_yae_high_dc
                    stiffness_1e6_event:lee_yae_high_dc)
            unchecked+=(paper_contact:lee_yae_high_dc); label=demo; shift ;;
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

runs=() outs=() checked_outs=()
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
  [[ $design == impedance_baseline || " ${unchecked[*]} " == *" $s "* ]] || checked_outs+=("$out")
done

for o in "${outs[@]}"; do rm -f "$o/run.lcm"; done  # the live relay must not replay old logs
relay= live=${HIL_LIVE:-auto}
if [[ $live == auto ]]; then
  if [[ -t 2 ]]; then live=1; else
    live=0
    echo "hil: live telemetry off (not a terminal); HIL_LIVE=1 relays the runs to \`make spy\`; afterwards: make spy LOG=<run>/run.lcm" >&2
  fi
fi
if [[ $live == 1 ]]; then
  live_url=${HIL_LIVE_URL:-${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}}
  # (not `ldd | grep -q`: with pipefail, grep quitting early can fail the pipeline by SIGPIPE)
  if [[ ! -x $bin/hc-lcm-follow || $(ldd "$bin/hostsim" 2>/dev/null) != *liblcm* ]]; then
    echo "hil: no live telemetry ($bin/hc-lcm-follow missing or hostsim built without LCM); each run's run.lcm replays: make spy LOG=<run>/run.lcm" >&2
  elif [[ $live_url == udpm://* ]] && ! hostsim/telemetry/lcm-route.sh ensure; then
    echo "hil: no live telemetry until the route above is set; each run's run.lcm replays afterwards: make spy LOG=<run>/run.lcm" >&2
  else
    mkdir -p "$root"
    logs=()
    for o in "${outs[@]}"; do logs+=("$o/run.lcm"); done
    "$bin/hc-lcm-follow" --lcm-url "$live_url" "${logs[@]}" 2>"$root/live-relay.txt" &
    relay=$!
    echo "hil: live telemetry on $live_url: run \`make spy\` in another terminal to watch every channel decoded" >&2
    echo "hil:   (one message per control step: in the TCG VM the lockstep loop runs below real time, measured 65-190 steps/s, so lcm-spy shows that rate, not 1 kHz)" >&2
  fi
fi

t0=$(date +%s)
# One vCPU per VM: lockstep is a ping-pong between two processes, and cross-vCPU wake-ups under
# TCG cost more than they save (1 s of the contact scenario: 11 s wall with 1 vCPU, 30 s with 2).
# Lockstep runs go to HIL_VMS runners at once instead [the CPU count, at most 2 and at most the
# runs], each with its own interface (vcan0, vcan1: in the VM each runner is its own VM, natively
# they share the kernel), taking the next run from a shared queue when it is free; a TCG VM keeps
# one core busy, so two halve the wall time on 2 cores. Realtime runs go one after the other: a
# second runner would disturb their timing.
vms=${HIL_VMS:-$(nproc)}
[[ $vms =~ ^[1-9][0-9]*$ ]] || { echo "hil.sh: HIL_VMS must be a positive integer, not '$vms'" >&2; exit 2; }
((vms <= 2)) || vms=2
((vms <= ${#runs[@]})) || vms=${#runs[@]}
[[ $mode == lockstep ]] || vms=1
queue= pids=()
if ((vms > 1)); then mkdir -p "$root" && queue=$(mktemp -d "$root/.queue.XXXXXX"); fi
for ((g = 0; g < vms; g++)); do
  HIL_IF=vcan$g HIL_QUEUE=$queue WITH_VCAN_IFS=vcan$g WITH_VCAN_SMP=${WITH_VCAN_SMP:-1} \
    tests/vm/with-vcan hostsim/hil/hil-inner.sh "$mode" "$kind" "${runs[@]}" &
  pids+=($!)
done
rc=0
for p in "${pids[@]}"; do wait "$p" || rc=$?; done
[[ -z $queue ]] || rm -rf "$queue"
echo "hil: runs took $(( $(date +%s) - t0 )) s" >&2
if [[ -n $relay ]]; then
  kill -TERM "$relay" 2>/dev/null
  wait "$relay" && rs=ok || rs="FAILED: some messages did not reach the viewer (the logs are complete)"
  echo "hil: live relay $rs ($root/live-relay.txt)" >&2
fi
for o in "${outs[@]}"; do
  if [[ -f $o/summary.json ]]; then
    hostsim/hil/plot.sh "$o" || echo "hil.sh: plots of $o failed" >&2
  fi
done
# Every run's telemetry (hostsim/telemetry/check-run.sh --replay, 2-4 s a run): run.lcm complete,
# hostsim's channels = can2lcm's on bus.log, HC_TRUTH = timeseries.csv, and run.lcm replays
# (lcm-logplayer) into a recording that holds the same messages. HIL_CHECK_TELEMETRY=0 skips it.
telem_bad=0
if [[ ${HIL_CHECK_TELEMETRY:-1} == 1 ]]; then
  for o in "${outs[@]}"; do
    [[ -f $o/run.lcm ]] || continue
    if BIN=$bin hostsim/telemetry/check-run.sh "$o" --replay >"$o/check-run.txt" 2>&1; then
      echo "hil: telemetry of $o: $(grep -c '^check-run: ok' "$o/check-run.txt") checks ok (run.lcm replays; $o/check-run.txt)" >&2
    else
      telem_bad=1
      echo "hil: telemetry of $o FAILED:" >&2
      grep '^check-run: FAIL' "$o/check-run.txt" >&2
    fi
  done
fi
sums=()
for o in "${outs[@]}"; do [[ -f $o/summary.json ]] && sums+=("$o/summary.json"); done
((${#sums[@]})) || { echo "hil.sh: no run produced a summary" >&2; exit 1; }
echo
[[ $kind == double ]] && echo "(controller: hostsim's TEST DOUBLE, not the firmware)"
"$bin/hiltable" "${sums[@]}"
echo
echo "outputs: ${outs[*]} (summary.json timeseries.csv bus.log run.lcm *.png)"
count() { grep -c "$1" "$2" || true; }  # grep -c prints 0 but fails on no match
if ((check)); then
  echo
  chk=() npass=0 nfail=0
  for o in "${checked_outs[@]}"; do [[ -f $o/summary.json ]] && chk+=("$o/summary.json") || nfail=$((nfail + 1)); done
  if ((${#chk[@]})); then
    "$bin/hiltable" --check "${chk[@]}" | tee "$root/checks.txt" || true
    npass=$((npass + $(count '^PASS ' "$root/checks.txt")))
    nfail=$((nfail + $(count '^FAIL ' "$root/checks.txt")))
  fi
  # every run's telemetry checks (check-run.sh above), the unchecked designs' runs included
  for o in "${outs[@]}"; do
    if [[ -f $o/check-run.txt ]]; then
      npass=$((npass + $(count '^check-run: ok' "$o/check-run.txt")))
      nfail=$((nfail + $(count '^check-run: FAIL' "$o/check-run.txt")))
    elif [[ ${HIL_CHECK_TELEMETRY:-1} == 1 ]]; then
      nfail=$((nfail + 1)); echo "FAIL $o: no telemetry check (no run.lcm)"
    fi
  done
  ((rc == 0)) || { nfail=$((nfail + 1)); echo "FAIL the runs themselves (exit $rc)"; }
  echo "$label: $npass checks passed, $nfail failed"
  ((nfail == 0)) || rc=1
fi
exit $rc
