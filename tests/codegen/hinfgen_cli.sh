#!/usr/bin/env bash
# hinfgen_cli.sh: the hinfgen tool end to end on the paper's spec and on bad specs.
# Usage: tests/codegen/hinfgen_cli.sh BIN_DIR   (run from the repository root)
set -uo pipefail
source tests/tools/tap.sh
bin=${1:-build/bin}/hinfgen
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# The paper's example: exit 0, every required report key present, numbers are JSON numbers.
"$bin" --spec codegen/specs/lee_yae_example.toml --out "$out/paper" >"$out/log" 2>&1
expect_eq "paper spec exits 0" 0 $?
for k in gamma_lower_bound gamma_opt gamma_achieved q_order q_poles closed_loop_stable sff22_dc sxx11_dc \
         q_dc h_dc h_poles h_hsv synthesis_s; do
  check "report.json has $k" grep -q "\"$k\": [-0-9\[tf]" "$out/paper/report.json"
done
check "no NaN/inf in report.json" bash -c "! grep -qiE ':[[:space:]]*\[?-?(nan|inf)' '$out/paper/report.json'"
check "closed loop stable" grep -q '"closed_loop_stable": true' "$out/paper/report.json"
g=$(sed -n 's/.*"gamma_opt": \([0-9.e+-]*\).*/\1/p' "$out/paper/report.json")
check "gamma_opt >= 0.1 (got $g)" awk -v g="$g" 'BEGIN { exit !(g >= 0.1 && g < 0.101) }'
t=$(sed -n 's/.*"synthesis_s": \([0-9.e+-]*\).*/\1/p' "$out/paper/report.json")
check "synthesis under 1 s (got $t s)" awk -v t="$t" 'BEGIN { exit !(t < 1.0) }'
for f in report.md fig3_sxx.png fig4_sff.png; do check "$f written" test -s "$out/paper/$f"; done
check "report.md names the paper's S_ff,22(0)" grep -q "0.1064" "$out/paper/report.md"

# Bad spec: exits non-zero, message names file, line and key.
sed 's/^rho = 1.0e-6.*/rho = -1.0/' codegen/specs/lee_yae_example.toml >"$out/bad.toml"
"$bin" --spec "$out/bad.toml" --out "$out/bad" >"$out/badlog" 2>&1
rc=$?
check "bad spec exits non-zero (rc $rc)" test "$rc" -ne 0
line=$(grep -n '^rho = -1.0' "$out/bad.toml" | cut -d: -f1)
check "bad spec message names file:line and key" grep -q "bad.toml:$line: key 'weights.rho': expected > 0" "$out/badlog"
check "bad spec writes no report" test ! -e "$out/bad/report.json"

# Standard-assumption violation diagnosed by name: rho so small that D12 loses rank.
sed 's/^rho = 1.0e-6.*/rho = 1.0e-300/' codegen/specs/lee_yae_example.toml >"$out/rank.toml"
"$bin" --spec "$out/rank.toml" --out "$out/rank" >"$out/ranklog" 2>&1
check "D12 rank violation exits non-zero" test $? -ne 0
check "D12 rank violation is named" grep -q "D12 does not have full column rank" "$out/ranklog"
finish
