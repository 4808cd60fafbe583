#!/usr/bin/env bash
# test_hccmd.sh: hccmd (can/tools/hccmd.cpp) against a running fw-linux inside
# tests/vm/with-vcan (tests/can/hccmd_inner.sh). The runner's own failure (exit 125: no VM, no
# kernel; 124: timeout) is reported as one failed test, never as a pass.
set -uo pipefail
BIN=${BIN:-build/bin}
WITH_VCAN_SMP=${WITH_VCAN_SMP:-1} BIN=$BIN tests/vm/with-vcan -t 600 -- env BIN="$BIN" bash tests/can/hccmd_inner.sh
rc=$?
if ((rc == 125 || rc == 124)); then
  echo "[  FAILED  ] 1 test(s): with-vcan could not run the suite (exit $rc)"
fi
exit $rc
