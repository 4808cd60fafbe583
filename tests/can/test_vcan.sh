#!/usr/bin/env bash
# test_vcan.sh: the vcan suite: tests/can/vcan_inner.sh inside tests/vm/with-vcan. The runner's
# own failure (exit 125: no VM, no kernel) is reported as one failed test, never as a pass.
set -uo pipefail
BIN=${BIN:-build/bin}
BIN=$BIN tests/vm/with-vcan -t 600 -- env BIN="$BIN" bash tests/can/vcan_inner.sh
rc=$?
if ((rc == 125 || rc == 124)); then
  echo "[  FAILED  ] 1 test(s): with-vcan could not run the suite (exit $rc)"
fi
exit $rc
