#!/usr/bin/env bash
# test_help.sh: `make help` lists every target and variable a user can give: each .PHONY target
# of the Makefile and the .mk files (but the internal steps below) appears as "make NAME", each
# `?=` variable as its own line; and the include list names every .mk file in the tree.
set -uo pipefail
cd "$(dirname "$0")/../.."
source tests/tools/tap.sh
# Steps that other targets call, not meant to be typed.
internal="fw-key-check fw-key-link fw-registry-check hc-version test-build check-build demo-build bench-build sanitize-build sanitize-run"
mk=(Makefile $(sed -n 's/^include //p' Makefile))
help=$(make --no-print-directory help 2>&1)
expect_eq "make help exits 0" 0 $?
for t in $(sed -n 's/^\.PHONY: *//p' "${mk[@]}" | tr ' ' '\n' | sort -u); do
  [[ " $internal " == *" $t "* ]] && continue
  check "make help lists target $t" grep -qE "^  make $t( |$)" <<<"$help"
done
for v in $(grep -hoE '^[A-Z_]+ *\?=' "${mk[@]}" | tr -d ' ?=' | sort -u); do
  check "make help lists variable $v" grep -qE "^  $v( |$)" <<<"$help"
done
for f in $(git ls-files '*.mk'); do
  check "the Makefile includes $f" grep -qw "$f" <<<"${mk[*]}"
done
finish
