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

# Standard-assumption violation diagnosed by name, before synthesis: rho so small that D12 loses rank.
sed 's/^rho = 1.0e-6.*/rho = 1.0e-300/' codegen/specs/lee_yae_example.toml >"$out/rank.toml"
"$bin" --spec "$out/rank.toml" --out "$out/rank" >"$out/ranklog" 2>&1
check "D12 rank violation exits non-zero" test $? -ne 0
check "D12 rank violation is named" grep -q "does not have full column rank.*\[d12_rank_deficient\]" "$out/ranklog"
check "D12 rank violation stops before synthesis" bash -c "! grep -q gamma_opt '$out/ranklog'"

# Every bad spec of tests/codegen/bad_specs/: exit status 1, one line "hinfgen: FILE:LINE: key 'KEY': ...
# [KIND]" naming the line marked #<- in the file, no synthesis run and no report written.
for f in tests/codegen/bad_specs/*.toml; do
  b=$(basename "$f" .toml)
  kind=$(sed -n 's/^# expect-kind: //p' "$f")
  key=$(sed -n 's/^# expect-key: //p' "$f")
  line=$(grep -n '#<-' "$f" | head -n 1 | cut -d: -f1)
  "$bin" --spec "$f" --out "$out/bad_$b" --no-plots >"$out/$b.log" 2>&1
  rc=$?
  expect_eq "$b: exit status" 1 "$rc"
  if [[ $kind == syntax ]]; then head="hinfgen: $f:$line: TOML syntax error"; else head="hinfgen: $f:$line: key '$key': "; fi
  got=$(grep -F "hinfgen: $f:" "$out/$b.log" | head -n 1)
  check "$b: message '$head... [$kind]' (got: $got)" \
    bash -c '[[ "$1" == "$2"* && "$1" == *" [$3]" ]]' _ "$got" "$head" "$kind"
  check "$b: nothing synthesized or written" bash -c "! grep -q gamma_opt '$out/$b.log' && test ! -e '$out/bad_$b/report.json'"
done
finish
