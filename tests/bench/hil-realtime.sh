#!/usr/bin/env bash
# hil-realtime.sh OUT [BIN] [SCENARIO] [WALL_S]: one realtime HIL run over vcan0 (run it inside
# tests/vm/with-vcan): BIN/fw-linux --realtime (the paper design; the firmware test design
# when codegen has not built fw-linux) against BIN/hostsim --realtime on SCENARIO
# (default tests/bench/realtime_60s.toml, 61 s), ended after WALL_S s of wall time (default 60:
# a host that keeps the period runs 60 of the 61 s; one that cannot, e.g. the TCG VM, still
# gives 60 s of timing samples, over fewer simulated seconds). hostsim writes OUT/summary.json with its
# period error, wake lateness and round-trip statistics; fw-linux's exit summary (its own period
# error, wake lateness and compute time) goes to OUT/controller.log. Commands are signed as in
# hil-lockstep.sh: HC_KEY_FILE (default BIN/../keys/hc_cmac.key) for fw-linux, RFC 4493's
# example key (written to OUT/test.key) for fw-linux-testdesign.
set -uo pipefail
out=$1 bin=${2:-build/bin} scen=${3:-tests/bench/realtime_60s.toml} wall=${4:-60}
mkdir -p "$out"
ctl=("$(dirname "$bin")/tests/firmware/fw-linux-testdesign" --if vcan0 --realtime --design test_gain --auto-run)
key=$out/test.key
printf '\053\176\025\026\050\256\322\246\253\367\025\210\011\317\117\074' >"$key"
if [[ -x $bin/fw-linux ]]; then
  ctl=("$bin/fw-linux" --if vcan0 --realtime --design lee_yae_example --auto-run)
  key=${HC_KEY_FILE:-$(dirname "$bin")/keys/hc_cmac.key}
fi
"${ctl[@]}" >"$out/controller.log" 2>&1 &
pid=$!
"$bin/hostsim" --scenario "$scen" --if vcan0 --realtime --out "$out" \
  --controller-label "$(basename "${ctl[0]}") ${ctl[5]} (realtime)" --key-file "$key" --wait-controller-s 60 --max-wall-s "$wall" --progress
rc=$?
kill -TERM "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
exit $rc
