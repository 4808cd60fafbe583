#!/usr/bin/env bash
# plot.sh OUT: force.png, position.png and contact_zoom.png of the run in OUT (gnuplot).
set -euo pipefail
out=$1
command -v gnuplot >/dev/null || { echo "plot.sh: gnuplot not found (make deps installs gnuplot-nox)" >&2; exit 1; }
tc=$(sed -n 's/^ *"contact_time_s": \([-0-9.e+]*\).*/\1/p' "$out/summary.json")
[[ -n $tc && $tc != -1 ]] || tc=0
title=$(sed -n 's/^ *"scenario": "\(.*\)".*/\1/p' "$out/summary.json")/$(sed -n 's/^ *"design": "\(.*\)".*/\1/p' "$out/summary.json")
gnuplot -e "csv='$out/timeseries.csv'; outdir='$out'; tc=$tc; title='$title'" \
  "$(dirname "$0")/plots.gp"
