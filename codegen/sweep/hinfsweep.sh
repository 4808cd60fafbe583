#!/usr/bin/env bash
# hinfsweep.sh: hinfgen over a grid of specs derived from one base spec; writes the grid's
# results as JSON and, from that JSON, a Markdown table.
#
#   codegen/sweep/hinfsweep.sh [--hinfgen BIN] [--base SPEC] [--out DIR] [--jobs N]
#                              [--points "E,TS,DELAY,RHO ..."] [--timeout S]
#   codegen/sweep/hinfsweep.sh --table FILE.json          # the Markdown table of a result file
#
# Grid (default): E in {1e3, 1e4, 1e5, 1e6, 1e7} N/m (both axes: environment.stiffness_n_per_m),
# ts_s in {1e-4, 5e-4, 1e-3, 2e-3}, delay_steps in {0, 1, 2}, rho in {1e-8, 1e-6, 1e-4, 1e-2};
# everything else as in the base spec (default: the paper's, codegen/specs/lee_yae_example.toml)
# except the stiffness range (`stiffness_range_n_per_m`, `stiffness_grid_points`), which is
# removed: it is a robustness demand around the paper's surface, not part of the problem.
#
# Verdict of each point:
#   emitted   hinfgen exited 0; gamma_opt, gamma_opt_discrete, gamma_emitted, order from report.json
#   refused   hinfgen exited non-zero with a named reason that is a fact about the problem: a spec
#             gate kind ("[ts_too_coarse]", ...) or an implementation-stage refusal whose message
#             says "refusing" (a computed figure against the limit the spec sets)
#   conditioning  refused because the sampled-data problem's conditioning (sigma_min(D12) against
#             the plant's scale, printed) left no verified central controller: a limit of the
#             numerics at that rho, measured, not a fact about the problem
#   failed    anything else: a numerical failure (the sweep exits 1 if any point failed)
#   timeout   the point took longer than --timeout seconds (also exit 1)
# Every child is run with argv (no shell sees a path or a number).
set -uo pipefail

hinfgen=build/bin/hinfgen
base=codegen/specs/lee_yae_example.toml
out=build/sweep
jobs=2
timeout_s=60
points=""
table=""

usage() { sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --hinfgen) hinfgen=$2; shift 2 ;;
    --base) base=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --points) points=$2; shift 2 ;;
    --table) table=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "hinfsweep: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

# The Markdown table of a result file (one "point" object per line, as written below).
md_table() {
  local f=$1
  [ -f "$f" ] || { echo "hinfsweep: $f: no such file" >&2; return 1; }
  echo "| E (N/m) | ts (s) | delay | rho | verdict | gamma_opt | gamma_opt_discrete | gamma_emitted | order | reason |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  local line k row
  grep '"verdict"' "$f" | while IFS= read -r line; do
    row="|"
    for k in e_n_per_m ts_s delay_steps rho verdict gamma_opt gamma_opt_discrete gamma_emitted order; do
      row+=" $(printf '%s' "$line" | sed -n "s/.*\"$k\": \"\{0,1\}\([^,\"]*\).*/\1/p" | sed 's/^null$/-/') |"
    done
    row+=" $(printf '%s' "$line" | sed -n 's/.*"reason": "\(.*\)"}.*/\1/p') |"
    printf '%s\n' "$row"
  done
  local n e r c fl
  n=$(grep -c '"verdict"' "$f"); e=$(grep -c '"verdict": "emitted"' "$f")
  r=$(grep -c '"verdict": "refused"' "$f"); c=$(grep -c '"verdict": "conditioning"' "$f")
  fl=$(grep -cE '"verdict": "(failed|timeout)"' "$f")
  echo
  echo "$n points: $e emitted, $r refused with a named reason, $c refused on measured conditioning, $fl failed."
}
if [ -n "$table" ]; then md_table "$table"; exit $?; fi

[ -x "$hinfgen" ] || { echo "hinfsweep: $hinfgen: not an executable" >&2; exit 2; }
[ -f "$base" ] || { echo "hinfsweep: $base: not a regular file" >&2; exit 2; }
if [ -z "$points" ]; then
  for e in 1.0e3 1.0e4 1.0e5 1.0e6 1.0e7; do
    for ts in 1.0e-4 5.0e-4 1.0e-3 2.0e-3; do
      for d in 0 1 2; do
        for r in 1.0e-8 1.0e-6 1.0e-4 1.0e-2; do points+="$e,$ts,$d,$r "; done
      done
    done
  done
fi
mkdir -p "$out/points" || exit 2

# The base spec's robot description, as an absolute path: the point specs live under $out.
urdf_rel=$(sed -n 's/^urdf = "\([^"]*\)".*/\1/p' "$base" | head -1)
case $urdf_rel in
  /*) urdf_abs=$urdf_rel ;;
  *) urdf_abs=$(realpath -m "$(dirname "$base")/$urdf_rel") ;;
esac
case $urdf_abs in *'"'*|*'|'*|*'\'*) echo "hinfsweep: $urdf_abs: a path with \", | or \\ cannot be written into a spec" >&2; exit 2 ;; esac

# One point: writes $out/points/<tag>.json (one line) from the child's exit status and report.
run_point() {
  local e=$1 ts=$2 d=$3 r=$4
  local tag="E${e}_ts${ts}_d${d}_rho${r}" dir spec log rc verdict reason go gd ge ord
  dir="$out/points/$tag"
  spec="$dir.toml"
  log="$dir.log"
  rm -rf "$dir"
  sed -e "s/^stiffness_n_per_m = .*/stiffness_n_per_m = [$e, $e]/" -e "s/^ts_s = .*/ts_s = $ts/" \
      -e "s|^urdf = .*|urdf = \"$urdf_abs\"|" \
      -e "s/^delay_steps = .*/delay_steps = $d/" -e "s/^rho = .*/rho = $r/" \
      -e '/^stiffness_range_n_per_m/d' -e '/^stiffness_grid_points/d' "$base" >"$spec"
  timeout "$timeout_s" "$hinfgen" --spec "$spec" --out "$dir" --no-plots >"$log" 2>&1
  rc=$?
  go=null gd=null ge=null ord=null reason=""
  num() { sed -n "s/.*\"$1\": \([-0-9.eE+]*\)[,}].*/\1/p" "$dir/report.json" | head -1; }
  if [ $rc -eq 0 ] && [ -f "$dir/report.json" ]; then
    verdict=emitted
    go=$(num gamma_opt); gd=$(num gamma_opt_discrete); ge=$(num gamma_emitted); ord=$(num emitted_order)
    reason=$(sed -n 's/.*emitted \([^ ]*\) order.*/\1/p' "$log" | head -1)
  elif [ $rc -eq 124 ]; then
    verdict=timeout reason="no result within $timeout_s s"
  else
    reason=$(grep '^hinfgen: ' "$log" | grep -v ': gamma_opt ' | head -1 | sed 's/^hinfgen: //')
    [ -n "$reason" ] || reason="exit $rc without a message"
    if printf '%s' "$reason" | grep -q 'ill-conditioned'; then verdict=conditioning
    elif printf '%s' "$reason" | grep -qE '\[[a-z_0-9]+\]$|refusing'; then verdict=refused; else verdict=failed; fi
    # the kind first (the message is cut below), the spec's temporary path dropped
    reason="$(printf '%s' "$reason" | grep -oE '\[[a-z_0-9]+\]$') $(printf '%s' "$reason" | sed "s|^$spec:||")"
    if [ -f "$dir/report.json" ]; then go=$(num gamma_opt); fi
    [ -n "$go" ] || go=null
  fi
  for v in go gd ge ord; do [ -n "${!v}" ] || printf -v "$v" null; done
  reason=$(printf '%s' "$reason" | tr -d '\n' | sed 's/[\\"]/ /g; s/|/\//g' | cut -c1-220)
  printf '  {"e_n_per_m": %s, "ts_s": %s, "delay_steps": %s, "rho": %s, "verdict": "%s", "gamma_opt": %s, "gamma_opt_discrete": %s, "gamma_emitted": %s, "order": %s, "reason": "%s"}\n' \
    "$e" "$ts" "$d" "$r" "$verdict" "$go" "$gd" "$ge" "$ord" "$reason" >"$dir.json"
  rm -rf "$dir"
}

t0=$(date +%s)
n=0
for p in $points; do
  IFS=, read -r e ts d r <<<"$p"
  run_point "$e" "$ts" "$d" "$r" &
  n=$((n + 1))
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
done
wait
{
  echo "{\"base_spec\": \"$(printf '%s' "$base" | sed 's/[\\"]/_/g')\", \"points\": ["
  first=1
  for p in $points; do
    IFS=, read -r e ts d r <<<"$p"
    f="$out/points/E${e}_ts${ts}_d${d}_rho${r}.json"
    [ $first -eq 1 ] || echo ","
    first=0
    tr -d '\n' <"$f"
  done
  echo
  echo "]}"
} >"$out/sweep.json"
md_table "$out/sweep.json" >"$out/sweep.md"
bad=$(grep -cE '"verdict": "(failed|timeout)"' "$out/sweep.json")
echo "hinfsweep: $n points in $(( $(date +%s) - t0 )) s -> $out/sweep.json, $out/sweep.md; $(tail -1 "$out/sweep.md")"
[ "$bad" -eq 0 ]
