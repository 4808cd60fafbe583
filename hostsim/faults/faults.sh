#!/usr/bin/env bash
# faults.sh: the fault-injection runs (hostsim/faults/README.md) and their table. Every case in
# hostsim/faults/cases/ (or those named) runs as a lockstep HIL run of build/bin/fw-linux against
# hostsim over a real vcan0, ALL IN ONE vcan runner (tests/vm/with-vcan boots its VM once), then
# build/bin/faulttable prints the table and writes OUT_ROOT/summary.json.
#   faults.sh [--check] [--out-root DIR] [CASE...]     CASE: a name in hostsim/faults/cases/
#   --check      also check the required behaviour per case (faulttable --check); exit 1 on a FAIL
#   --out-root   [build/faults]
# Output per case: DIR/<case>/ (summary.json timeseries.csv bus.log run.lcm controller.log
# hostsim.log hostsim.rc).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cd "$here/../.."
bin=${BIN:-build/bin}
root=build/faults check=0 names=()
while (($#)); do
  case $1 in
    --check) check=1; shift ;;
    --out-root) root=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    -*) echo "faults.sh: unknown option $1" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
for b in "$bin/fw-linux" "$bin/hostsim" "$bin/faulttable"; do
  [[ -x $b ]] || { echo "faults.sh: $b is missing (make all)" >&2; exit 1; }
done
cases=()
if ((${#names[@]})); then
  for n in "${names[@]}"; do
    f=hostsim/faults/cases/$n.toml
    [[ -f $f ]] || { echo "faults.sh: no case $f" >&2; exit 1; }
    cases+=("$f")
  done
else
  cases=(hostsim/faults/cases/*.toml)
fi
mkdir -p "$root"
t0=$(date +%s)
set +e
# One vCPU: lockstep is a ping-pong between two processes (hostsim/hil/hil.sh).
WITH_VCAN_SMP=${WITH_VCAN_SMP:-1} tests/vm/with-vcan hostsim/faults/faults-inner.sh "$root" "${cases[@]}"
rc=$?
set -e
echo "faults: ${#cases[@]} cases took $(( $(date +%s) - t0 )) s (runner exit $rc)" >&2
((rc == 0)) || { echo "faults.sh: the vcan runner failed (exit $rc)" >&2; exit 1; }
args=(--json "$root/summary.json" --miss-ms "${FAULT_MISS_MS:-1000}" --fault-wait-s "${FAULT_WAIT_S:-0.25}")
((check)) && args+=(--check)
# the table (faulttable's markdown rows) also to OUT_ROOT/table.md, for `make report`
set +e
"$bin/faulttable" "${args[@]}" "$root" "${cases[@]}" | tee "$root/faulttable.txt"
rc=${PIPESTATUS[0]}
set -e
grep '^|' "$root/faulttable.txt" >"$root/table.md" || true
exit "$rc"
