#!/usr/bin/env bash
# check-run.sh RUN_DIR [--replay|--spy]: check the telemetry a HIL run left in RUN_DIR (run.lcm from
# hostsim, bus.log from the candump logger) and convert it:
#   1. run.lcm decodes completely, no sequence number missing (lcm2csv --stats), and it is
#      written out as CSV per channel to RUN_DIR/lcm/ (the numbers the plots can be drawn from);
#   2. can2lcm on bus.log (the same decoder as on a real board) gives HC_CONTROLLER and HC_BUS
#      in RUN_DIR/can2lcm.lcm and RUN_DIR/can2lcm/, with no bad line, lost or corrupted frame;
#   3. hostsim published HC_CONTROLLER and HC_BUS from every bus frame through hc_bridge: they
#      equal can2lcm's from bus.log message by message, every field (utime included: both take
#      the frames' kernel receive times, in bus.log's whole microseconds); only log_utime, the
#      time each was written, differs;
#   4. HC_TRUTH in run.lcm equals timeseries.csv to its printed precision (%.9g, t_s %.4f),
#      column by column, row by row: the plots (drawn from the log) and the CSV agree;
#   5. cross-check of two independent decoders and of the timing convention: the torque hostsim
#      applied during step k+1 (HC_TRUTH tau_nm, hostsim's own CAN decode) equals the torque
#      frame can2lcm decoded from the bus for step k (one step of delay), for every step;
#   6. with --replay, run.lcm replays: lcm-logplayer publishes it (at about REPLAY_HZ [2000]
#      messages per second per channel) and a recording of the replay (lcm-log.sh) holds the
#      same messages as run.lcm. As root in a private network namespace (unshare -n).
#      With --spy, the same into lcm-spy under Xvfb (spy-check.sh): it finds the types,
#      RUN_DIR/spy/lcm-spy.png, and the replay recorded beside the viewer holds run.lcm's
#      messages (replayed at about 1 kHz).
# Prints one line per check; exits 1 if any failed. Environment: BIN (default build/bin),
# SPY_SPEED (replay speed for --spy; default so the run replays at about 1 kHz).
set -uo pipefail
(($# >= 1)) || { echo "usage: check-run.sh RUN_DIR [--replay|--spy]" >&2; exit 2; }
dir=$1 spy=${2:-}
[[ -z $spy || $spy == --replay || $spy == --spy ]] || { echo "usage: check-run.sh RUN_DIR [--replay|--spy]" >&2; exit 2; }
here=$(dirname "$0")
bin=${BIN:-build/bin}
bad=0
ok() { echo "check-run: ok    $*"; }
no() { echo "check-run: FAIL  $*"; bad=1; }
[[ -f $dir/run.lcm && -f $dir/bus.log ]] || { echo "check-run: $dir has no run.lcm and bus.log" >&2; exit 1; }

"$bin/lcm2csv" --stats "$dir/run.lcm" >"$dir/lcm-stats.txt" 2>&1 && ok "run.lcm complete: $(awk '$1 ~ /^HC_/ {printf "%s %s ", $1, $2}' "$dir/lcm-stats.txt")" \
  || no "run.lcm: messages missing or undecodable (see $dir/lcm-stats.txt)"
"$bin/lcm2csv" "$dir/run.lcm" "$dir/lcm" 2>/dev/null && ok "run.lcm -> $dir/lcm/*.csv" || no "lcm2csv $dir/run.lcm"

rm -f "$dir/can2lcm.lcm"
if "$bin/can2lcm" "$dir/bus.log" --lcm-url "file://$(cd "$dir" && pwd)/can2lcm.lcm?mode=w" 2>"$dir/can2lcm.txt"; then
  ok "can2lcm on bus.log: no bad line"
else
  no "can2lcm on bus.log (see $dir/can2lcm.txt)"
fi
errs=$(awk '$2 ~ /^0x/ { l += $6; c += $7; o += $8 } END { print l + 0, c + 0, o + 0 }' "$dir/can2lcm.txt")
[[ $errs == "0 0 0" ]] && ok "bus.log: no frame lost, corrupted or bad" || no "bus.log: lost/crc/other = $errs"
"$bin/lcm2csv" "$dir/can2lcm.lcm" "$dir/can2lcm" 2>/dev/null || no "lcm2csv $dir/can2lcm.lcm"

# 3: hostsim's bridge channels against can2lcm's, every column but log_utime
same() {  # same NAME A.csv B.csv: equal apart from the first column (log_utime)
  if [[ -f $2 && -f $3 ]] && cmp -s <(cut -d, -f2- "$2") <(cut -d, -f2- "$3"); then
    ok "$1 ($(($(wc -l <"$2") - 1)) messages)"
  else
    no "$1: $(diff <(cut -d, -f2- "$2" 2>/dev/null) <(cut -d, -f2- "$3" 2>/dev/null) | head -n 3 | cut -c1-120 | tr '\n' ' ')"
  fi
}
for ch in HC_CONTROLLER HC_BUS; do
  same "$ch: hostsim's = can2lcm's on bus.log, message by message" "$dir/lcm/$ch.csv" "$dir/can2lcm/$ch.csv"
done

# 4: HC_TRUTH against timeseries.csv (columns by name; t_s is printed %.4f, contact %d)
ts=$dir/timeseries.csv
if [[ -f $ts && -f $dir/lcm/HC_TRUTH.csv ]]; then
  res=$(awk -F, -v map="t_s:t_s q1_rad:q_rad_0 q2_rad:q_rad_1 qd1_rad_s:qd_rad_s_0 qd2_rad_s:qd_rad_s_1
      x_m:x_m z_m:z_m xd_m:x_d_m zd_m:z_d_m fx_n:f_contact_n_0 fz_n:f_contact_n_1 fs_x_n:f_sensor_n_0
      fs_z_n:f_sensor_n_1 fd_x_n:f_d_n_0 fd_z_n:f_d_n_1 tau1_nm:tau_nm_0 tau2_nm:tau_nm_1
      penetration_m:penetration_m contact:in_contact fz_peak_n:fz_peak_n" '
    FNR == 1 { for (i = 1; i <= NF; i++) col[FILENAME == ARGV[1], $i] = i; next }
    FILENAME == ARGV[1] { nts = FNR - 1; for (i = 1; i <= NF; i++) tsv[FNR - 1, i] = $i; next }
    { nl = FNR - 1; for (i = 1; i <= NF; i++) lv[FNR - 1, i] = $i }
    END {
      npairs = split(map, pairs, /[ \n]+/); bad = 0; cells = 0; first = ""
      for (p = 1; p <= npairs; p++) {
        if (pairs[p] == "") continue
        split(pairs[p], nm, ":"); a = col[1, nm[1]]; b = col[0, nm[2]]
        if (!a || !b) { print "no column " (a ? nm[2] " in HC_TRUTH" : nm[1] " in timeseries.csv"); exit }
        fmt = nm[1] == "t_s" ? "%.4f" : nm[1] == "contact" ? "%d" : "%.9g"
        for (k = 1; k <= nts && k <= nl; k++) {
          cells++; got = sprintf(fmt, lv[k, b])
          if (got != tsv[k, a]) { bad++; if (first == "") first = sprintf("row %d %s: timeseries %s, log %s", k, nm[1], tsv[k, a], got) }
        }
      }
      if (nts != nl) { print "rows: timeseries " nts ", HC_TRUTH " nl; exit }
      print (bad ? bad " of " cells " cells differ, first " first : "ok " cells " cells, " nts " rows")
    }' "$ts" "$dir/lcm/HC_TRUTH.csv")
  [[ $res == ok* ]] && ok "HC_TRUTH = timeseries.csv to its printed precision: ${res#ok }" \
    || no "HC_TRUTH vs timeseries.csv: $res"
else
  no "no timeseries.csv or HC_TRUTH CSV to compare"
fi

# 5: columns by name from the headers
col() { head -n1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
t=$dir/lcm/HC_TRUTH.csv c=$dir/can2lcm/HC_CONTROLLER.csv
if [[ -f $t && -f $c ]]; then
  res=$(awk -F, -v t0="$(col "$t" tau_nm_0)" -v t1="$(col "$t" tau_nm_1)" \
            -v c0="$(col "$c" tau_nm_0)" -v c1="$(col "$c" tau_nm_1)" '
    FNR == 1 { next }
    FILENAME == ARGV[1] { ta[FNR - 2] = $t0 "," $t1; nt = FNR - 1; next }
    { ca[FNR - 2] = $c0 "," $c1; nc = FNR - 1 }
    END { m = 0; n = 0
          for (k = 0; k + 1 < nt && k < nc; k++) { n++; if (ta[k + 1] == ca[k]) m++ }
          print m, n }' "$t" "$c")
  read -r m n <<<"$res"
  if [[ $n -gt 0 && $m == "$n" ]]; then
    ok "applied torque at step k+1 == torque frame of step k, $m of $n steps"
  else
    no "applied torque vs torque frames: $m of $n steps agree"
  fi
else
  no "no HC_TRUTH or HC_CONTROLLER CSV to cross-check"
fi

# speed HZ: lcm-logplayer's speed for about HZ messages per second per channel
speed() { awk -v r="$(awk '$1 == "HC_TRUTH" { print $5 }' "$dir/lcm-stats.txt")" -v hz="$1" \
  'BEGIN { if (r + 0 <= 0) r = 1000; s = hz / r; if (s < 1) s = 1; printf "%.2f", s }'; }
if [[ $spy == --replay ]]; then
  isolate=(); [[ $(id -u) -eq 0 ]] && isolate=(unshare -n)
  rm -rf "$dir/replay" && mkdir -p "$dir/replay"
  if BIN=$bin LCM_LOG_STRICT=1 "${isolate[@]}" "$here/lcm-log.sh" "$dir/replay/replay.lcm" \
       lcm-logplayer -s "$(speed "${REPLAY_HZ:-2000}")" "$dir/run.lcm" >"$dir/replay/replay.txt" 2>&1; then
    ok "run.lcm replayed by lcm-logplayer and recorded again, nothing missing"
  else
    no "replay of run.lcm (see $dir/replay/replay.txt)"
  fi
  "$bin/lcm2csv" "$dir/replay/replay.lcm" "$dir/replay/csv" 2>/dev/null
  for ch in HC_TRUTH HC_CONTROLLER HC_BUS; do
    same "$ch: the replay holds run.lcm's messages" "$dir/lcm/$ch.csv" "$dir/replay/csv/$ch.csv"
  done
fi
if [[ $spy == --spy ]]; then
  # replay at about 1 kHz: speed = 1000 Hz / the log's rate
  speed=${SPY_SPEED:-$(speed 1000)}
  mkdir -p "$dir/spy"
  SPY_SHOT_AFTER=${SPY_SHOT_AFTER:-2} "$here/spy-check.sh" "$dir/spy" lcm-logplayer -s "$speed" "$dir/run.lcm" \
    >"$dir/spy/check.txt" 2>&1 || true
  found=$(grep -o 'Found [0-9]* LCM types' "$dir/spy/lcm-spy.log" 2>/dev/null | head -n1)
  [[ $found == "Found 3 LCM types" && -s $dir/spy/lcm-spy.png ]] \
    && ok "lcm-spy on the replayed run: $found, $dir/spy/lcm-spy.png" || no "lcm-spy check (see $dir/spy/)"
  rm -rf "$dir/spy/replay-csv"
  "$bin/lcm2csv" "$dir/spy/spy-check.lcm" "$dir/spy/replay-csv" 2>/dev/null
  for ch in HC_TRUTH HC_CONTROLLER HC_BUS; do
    same "$ch: the replay into lcm-spy holds run.lcm's messages" "$dir/lcm/$ch.csv" "$dir/spy/replay-csv/$ch.csv"
  done
fi
exit $bad
