#!/usr/bin/env bash
# faults-inner.sh OUT_ROOT CASE_FILE...: the fault cases as lockstep HIL runs on vcan0, one after
# the other in ONE vcan runner (inside tests/vm/with-vcan; called by hostsim/faults/faults.sh),
# after the fault-free run of hostsim/faults/fault_base.toml (OUT_ROOT/fault_base/: the
# reference the force excursions are measured against).
# Per case OUT_ROOT/<case>/: controller.log (fw-linux's stderr and exit counters), hostsim.log,
# hostsim.rc, summary.json and timeseries.csv (hostsim; not for kill_plant, which kills it),
# bus.log (candump, every frame), run.lcm (when hostsim has LCM).
# Timing (lockstep has no clock but the plant's counter): hostsim waits --fault-wait-s 0.25
# (FAULT_WAIT_S) for a step the injector made unanswerable (a sensor frame of it removed, held or
# altered, its torque frame lost, the controller dead) and --timeout-s 1 for any other; so a lost
# step costs 0.25 s of wall time, and only a 1 s stall of the VM makes a spurious miss. fw-linux's
# plant watchdog (--lockstep-miss-ms 1000, FAULT_MISS_MS) latches after 3 x 1 s without a sensor
# step; 3 s is below 16 x 0.25 s, so an outage the 4-bit counter cannot show (16 steps) is still
# caught, and above the VM's stalls on a loaded machine (600 ms latched spurious faults there).
# Every fw-linux start takes the next boot epoch from OUT_ROOT/boot_epoch (--epoch-file). A case
# with a restart_replay fault gets its controller started again once hostsim killed it (the
# same arguments, the log appended to controller.log).
set -uo pipefail
root=$1
shift
bin=${BIN:-build/bin}
miss_ms=${FAULT_MISS_MS:-1000}
fault_wait_s=${FAULT_WAIT_S:-0.25}
key=${HC_KEY_FILE:-$(dirname "$bin")/keys/hc_cmac.key}
[[ -f $key ]] || { echo "faults-inner: no key file $key (HC_KEY_FILE; make builds it with fw-linux)" >&2; exit 1; }
lcm=0
ldd "$bin/hostsim" 2>/dev/null | grep -q liblcm && lcm=1
set -- hostsim/faults/fault_base.toml "$@"
n=$# i=0
for scen in "$@"; do
  i=$((i + 1))
  name=$(basename "$scen" .toml)
  out=$root/$name
  rm -rf "$out"
  mkdir -p "$out"
  absout=$(cd "$out" && pwd -P)
  echo "faults: [$i/$n] $name" >&2
  t0=$(date +%s.%N)
  fw_args=(--if vcan0 --lockstep --design lee_yae_example --auto-run --lockstep-miss-ms "$miss_ms"
           --epoch-file "$root/boot_epoch")
  if grep -q '^kind *= *"restart_replay"' "$scen"; then
    # pid: the restarter, which becomes the second controller (exec); ctl: the first one
    ( "$bin/fw-linux" "${fw_args[@]}" >"$out/controller.log" 2>&1 &
      echo $! >"$out/controller1.pid"
      wait $! 2>/dev/null
      echo "faults: the controller exited ($?); starting it again" >>"$out/controller.log"
      exec "$bin/fw-linux" "${fw_args[@]}" >>"$out/controller.log" 2>&1 ) &
    pid=$!
    while [[ ! -s $out/controller1.pid ]]; do sleep 0.01; done
    ctl=$(<"$out/controller1.pid")
  else
    "$bin/fw-linux" "${fw_args[@]}" >"$out/controller.log" 2>&1 &
    pid=$!
    ctl=$pid
  fi
  lcm_args=()
  ((lcm)) && lcm_args=(--lcm-url "file://$absout/run.lcm?mode=w")
  "$bin/hostsim" --scenario "$scen" --if vcan0 --lockstep --out "$out" \
    --controller-label fw-linux --bus-log "$out/bus.log" "${lcm_args[@]}" \
    --wait-controller-s 60 --timeout-s 1 --fault-wait-s "$fault_wait_s" --max-misses 0 \
    --controller-pid "$ctl" --key-file "$key" \
    >"$out/hostsim.log" 2>&1
  rc=$?
  echo "$rc" >"$out/hostsim.rc"
  # The firmware's own reaction to a dead plant takes max_missed_steps + 1 watchdog periods.
  [[ $name == kill_plant* ]] && sleep "$(awk -v m="$miss_ms" 'BEGIN { printf "%.3f", 4 * m / 1000 }')"
  [[ $ctl != "$pid" ]] && kill -TERM "$ctl" 2>/dev/null
  kill -TERM "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  echo "faults: $name done in $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s (hostsim exit $rc)" >&2
done
exit 0
