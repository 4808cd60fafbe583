#!/usr/bin/env bash
# hil-inner.sh MODE CONTROLLER RUN...: HIL runs on one CAN interface (HIL_IF, default vcan0),
# one after the other, inside tests/vm/with-vcan (natively or in the VM). Called by
# hostsim/hil/hil.sh, which may start several of these at once, each on its own interface.
#   MODE        lockstep | realtime
#   CONTROLLER  fw     -> build/bin/fw-linux --if IF --MODE --design DESIGN --auto-run
#               double -> build/tests/hostsim/ctl_double --if IF (TEST DOUBLE, not the HIL)
#   RUN         OUT_DIR:SCENARIO_FILE:DESIGN
#   HIL_QUEUE   a folder shared by runners given the same runs: each run goes to the runner that
#               claims it first (mkdir HIL_QUEUE/<number>, atomic); unset: every run here
# For each run: starts the controller, then hostsim, which logs every frame on the bus to
# OUT/bus.log (candump format), the LCM telemetry to OUT/run.lcm, and writes
# OUT/timeseries.csv and OUT/summary.json; then ends the controller with SIGTERM.
# Exits non-zero if any run failed. hostsim signs the operator commands with HC_KEY_FILE
# (default: make's link beside BIN, build/keys/hc_cmac.key, to HC_KEY_DIR's key), the key fw-linux was
# built with.
set -uo pipefail
mode=$1 kind=$2
shift 2
bin=${BIN:-build/bin}
hostsim=$bin/hostsim
key=${HC_KEY_FILE:-$(dirname "$bin")/keys/hc_cmac.key}
[[ -f $key ]] || { echo "hil-inner: no key file $key (HC_KEY_FILE; make builds it with fw-linux)" >&2; exit 1; }
canif=${HIL_IF:-vcan0}
n=$# i=0 failed=0
for run in "$@"; do
  i=$((i + 1))
  [[ -z ${HIL_QUEUE:-} ]] || mkdir "$HIL_QUEUE/$i" 2>/dev/null || continue
  IFS=: read -r out scen design <<<"$run"
  mkdir -p "$out"
  absout=$(cd "$out" && pwd -P)
  rm -f "$out"/{bus.log,run.lcm,summary.json,timeseries.csv,controller.log}
  case $kind in
    fw) ctl=("$bin/fw-linux" --if "$canif" "--$mode" --design "$design" --auto-run) label=fw-linux ;;
    double) ctl=("${CTL_DOUBLE:-build/tests/hostsim/ctl_double}" --if "$canif" --key-file "$key") label="ctl_double (TEST DOUBLE)" ;;
    *) echo "hil-inner: unknown controller '$kind'" >&2; exit 2 ;;
  esac
  echo "hil: [$i/$n] $(basename "$scen" .toml) with $design ($kind, $mode) -> $out" >&2
  "${ctl[@]}" >"$out/controller.log" 2>&1 &
  pid=$!
  lcm_args=()
  if [[ $(ldd "$hostsim" 2>/dev/null) == *liblcm* ]]; then  # (no `| grep -q`: SIGPIPE under pipefail)
    lcm_args=(--lcm-url "file://$absout/run.lcm?mode=w")
  fi
  # Lockstep in the VM runs 10-30x slower than real time: no wall-clock deadline in it, a
  # generous per-step timeout (counted as a miss, never a hang) and up to 60 s for the
  # controller to come up (step 0 is re-sent until it answers).
  "$hostsim" --scenario "$scen" --if "$canif" "--$mode" --design "$design" --out "$out" \
    --controller-label "$label" --key-file "$key" --bus-log "$out/bus.log" "${lcm_args[@]}" --wait-controller-s 60 --timeout-s 2 --progress
  rc=$?
  kill -TERM "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  if ((rc != 0)); then
    failed=$((failed + 1))
    echo "hil: run $out failed (hostsim exit $rc); controller log:" >&2
    tail -n 20 "$out/controller.log" >&2
  fi
done
((failed == 0))
