#!/usr/bin/env bash
# hil-lockstep.sh OUT [BIN]: one lockstep HIL run of hostsim/scenarios/paper_contact.toml over
# vcan0 (run it inside tests/vm/with-vcan). The controller is BIN/fw-linux with the paper design
# (lee_yae_example) when it is built; otherwise the same fw-linux program linked
# with the firmware test design (BUILD/tests/firmware/fw-linux-testdesign, test_gain), because the
# generated paper design needs codegen. hostsim
# writes OUT/summary.json with duration_s and wall_time_s: the lockstep speed is their ratio.
# hostsim signs the commands with the key the controller was built with: HC_KEY_FILE (default
# BIN/../keys/hc_cmac.key) for fw-linux, RFC 4493's example key (tests/firmware/test_key.c,
# written to OUT/test.key) for fw-linux-testdesign.
set -uo pipefail
out=$1 bin=${2:-build/bin}
mkdir -p "$out"
ctl=("$(dirname "$bin")/tests/firmware/fw-linux-testdesign" --if vcan0 --lockstep --design test_gain --auto-run)
key=$out/test.key
printf '\053\176\025\026\050\256\322\246\253\367\025\210\011\317\117\074' >"$key"
if [[ -x $bin/fw-linux ]]; then
  ctl=("$bin/fw-linux" --if vcan0 --lockstep --design lee_yae_example --auto-run)
  key=${HC_KEY_FILE:-$(dirname "$bin")/keys/hc_cmac.key}
fi
"${ctl[@]}" >"$out/controller.log" 2>&1 &
pid=$!
"$bin/hostsim" --scenario hostsim/scenarios/paper_contact.toml --if vcan0 --lockstep --out "$out" \
  --controller-label "$(basename "${ctl[0]}") ${ctl[5]}" --key-file "$key" --wait-controller-s 60 --timeout-s 2
rc=$?
kill -TERM "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
exit $rc
