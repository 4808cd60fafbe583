#!/usr/bin/env bash
# sweep_subset.sh: five points of codegen/sweep/hinfsweep.sh's grid (the whole grid is
# `make sweep`): each emits a verified design or is refused with a named reason, never a
# numerical failure. The points: the stiff surface that failed in the w-plane solver
# (E = 1e6 N/m), the paper's surface at the finest step, a soft surface at the coarsest step with
# two steps of delay and the largest rho, and a point the spec gate refuses (E = 1e7 N/m at
# 2 ms: the contact mode above Nyquist), and E = 1e7 N/m at 0.1 ms, where a minimal realization
# of Q once dropped the state that carries its DC gain. About 15 s.
# Usage: tests/codegen/sweep_subset.sh BIN_DIR   (run from the repository root)
set -uo pipefail
source tests/tools/tap.sh
bin=${1:-build/bin}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
codegen/sweep/hinfsweep.sh --hinfgen "$bin/hinfgen" --out "$out" --timeout 60 \
  --points "1.0e6,1.0e-3,1,1.0e-6 1.0e5,1.0e-4,0,1.0e-6 1.0e3,2.0e-3,2,1.0e-2 1.0e7,2.0e-3,1,1.0e-6 1.0e7,1.0e-4,1,1.0e-6" >"$out/log" 2>&1
expect_eq "sweep exits 0 (no failed point)" 0 $?
j="$out/sweep.json"
expect_eq "five points in sweep.json" 5 "$(grep -c '"verdict"' "$j")"
expect_eq "no point failed" 0 "$(grep -cE '"verdict": "(failed|timeout)"' "$j")"
check "E = 1e6 N/m emits a design" grep -q '"e_n_per_m": 1.0e6, "ts_s": 1.0e-3, "delay_steps": 1, "rho": 1.0e-6, "verdict": "emitted"' "$j"
g=$(sed -n 's/.*"e_n_per_m": 1.0e6.*"gamma_opt_discrete": \([0-9.e+-]*\), "gamma_emitted": \([0-9.e+-]*\).*/\1 \2/p' "$j")
check "E = 1e6 N/m: gamma_opt_discrete <= gamma_emitted <= 1.1 gamma_opt_discrete ($g)" \
  awk -v a="${g% *}" -v b="${g#* }" 'BEGIN { exit !(a > 0.1 && b >= a * (1 - 1e-6) && b <= 1.1 * a) }'
check "E = 1e7 N/m at 2 ms refused by the gate, by name" \
  grep -q '"e_n_per_m": 1.0e7, "ts_s": 2.0e-3.*"verdict": "refused".*"reason": "\[ts_too_coarse\]' "$j"
check "E = 1e7 N/m at 0.1 ms passes synthesis (emitted or refused by a spec criterion)" \
  grep -qE '"e_n_per_m": 1.0e7, "ts_s": 1.0e-4.*"verdict": "(emitted|refused)", "gamma_opt": 0.1' "$j"
check "the table is generated from the JSON" bash -c "codegen/sweep/hinfsweep.sh --table '$j' | grep -q '^5 points: '"
finish
