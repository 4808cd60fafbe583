#!/usr/bin/env bash
# plot.sh OUT: force.png, position.png and contact_zoom.png of the run in OUT (gnuplot), drawn
# from the run's LCM log: lcm2csv turns OUT/run.lcm into OUT/lcm/<channel>.csv and the plots
# read HC_TRUTH.csv, so the plots, the CSV and the log agree (hostsim/telemetry/check-run.sh
# checks HC_TRUTH against timeseries.csv to its printed precision). Without run.lcm (a hostsim
# built without LCM) it says so and plots timeseries.csv. Columns are found by name.
set -euo pipefail
out=$(realpath -- "$1")  # absolute: a path never starts with gnuplot's pipe characters
bin=${BIN:-build/bin}
command -v gnuplot >/dev/null || { echo "plot.sh: gnuplot not found (make deps installs gnuplot-nox)" >&2; exit 1; }
if [[ -f $out/run.lcm ]]; then
  [[ -x $bin/lcm2csv ]] || { echo "plot.sh: $bin/lcm2csv missing (make all)" >&2; exit 1; }
  rm -rf "$out/lcm"
  "$bin/lcm2csv" "$out/run.lcm" "$out/lcm" 2>"$out/lcm2csv.txt" ||
    { echo "plot.sh: lcm2csv $out/run.lcm failed: $(cat "$out/lcm2csv.txt")" >&2; exit 1; }
  csv=$out/lcm/HC_TRUTH.csv
  names=(t_s x_m z_m x_d_m z_d_m f_contact_n_0 f_contact_n_1 f_sensor_n_1 f_d_n_1 fz_peak_n penetration_m)
else
  echo "plot.sh: $out/run.lcm missing (hostsim without LCM): plotting $out/timeseries.csv" >&2
  csv=$out/timeseries.csv
  names=(t_s x_m z_m xd_m zd_m fx_n fz_n fs_z_n fd_z_n fz_peak_n penetration_m)
fi
header=$(head -n1 "$csv")
cols=
for i in "${!names[@]}"; do
  c=$(tr ',' '\n' <<<"$header" | grep -nx "${names[$i]}" | cut -d: -f1)
  [[ -n $c ]] || { echo "plot.sh: no column ${names[$i]} in $csv" >&2; exit 1; }
  cols+="$c "
done
tc=$(sed -n 's/^ *"contact_time_s": \([-0-9.e+]*\).*/\1/p' "$out/summary.json")
[[ -n $tc && $tc != -1 ]] || tc=0
title=$(sed -n 's/^ *"scenario": "\(.*\)".*/\1/p' "$out/summary.json")/$(sed -n 's/^ *"design": "\(.*\)".*/\1/p' "$out/summary.json")
# Every string goes to gnuplot as an argument (ARG1..ARG5), never into its script text.
gnuplot -c "$(dirname "$0")/plots.gp" "$csv" "$out" "$tc" "$title" "$cols"
