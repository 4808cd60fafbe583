#!/usr/bin/env bash
# test_demo_deps.sh: `make demo` builds everything it runs or checks, from an empty BUILD. Every
# tool the demo's scripts call ("$bin/NAME" in hostsim/hil/*.sh and the telemetry checks they
# run: check-run.sh, lcm-log.sh) must be built by `make demo-build` in a fresh BUILD directory,
# not only by `make test` (which builds every tool and would hide a missing one). Read from
# `make -n` (the plan, nothing is built), so it takes seconds.
set -uo pipefail
cd "$(dirname "$0")/../.."
source tests/tools/tap.sh
fresh=$(mktemp -d)
trap 'rm -rf "$fresh"' EXIT
plan=$(make --no-print-directory -n BUILD="$fresh/b" demo-build 2>&1)
expect_eq "make -n demo-build in a fresh BUILD exits 0" 0 $?
scripts=(hostsim/hil/*.sh hostsim/telemetry/check-run.sh hostsim/telemetry/lcm-log.sh)
tools=$(grep -ohE '\$\{?(bin|BIN)\}?/[a-zA-Z0-9_-]+' "${scripts[@]}" | sed 's#.*/##' | sort -u)
check "the demo's scripts name the tools they call" test -n "$tools"
for t in $tools; do
  check "make demo-build builds $t" grep -qE -- "-o $fresh/b/bin/$t( |\$)" <<<"$plan"
done
check "make demo-build generates the designs (hinfgen)" grep -q "hinfgen --spec codegen/specs/lee_yae_example.toml" <<<"$plan"
check "make demo-build prepares the VM image" grep -q "build-image.sh" <<<"$plan"
finish
