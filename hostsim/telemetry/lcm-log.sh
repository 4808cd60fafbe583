#!/usr/bin/env bash
# lcm-log.sh LOG CMD [ARGS...]: record every LCM channel to LOG while CMD runs, then print
# per-channel counts and the messages the recording missed (lcm2csv --stats). Every HIL run
# records its LCM log this way beside its candump log, e.g.
#   hostsim/telemetry/lcm-log.sh build/hil/paper_contact/telemetry.lcm build/bin/hostsim ...
# Replay a log into lcm-spy with `lcm-logplayer LOG` (while `make spy` runs).
#
# The recorder is hc-lcm-record, which writes the same log format as lcm-logger: lcm-logger
# 1.3.1 keeps LCM's default 30-message subscription queue and missed 5-40% of 3 x 1 kHz
# telemetry on this loaded 2-core machine, hc-lcm-record none (see lcm_record.c). Its receive
# buffer is raised to 4 MiB (recv_buf_size; the kernel caps it at net.core.rmem_max), and as
# root it runs at nice -5: the record of a run matters more than anything else on the machine.
#
# Exits with CMD's status; with LCM_LOG_STRICT=1 also non-zero when the recording missed
# messages. Environment: LCM_DEFAULT_URL (the URL CMD publishes on; default LCM's multicast),
# BIN (where the tools are, default build/bin).
set -uo pipefail
(($# >= 2)) || { echo "usage: lcm-log.sh LOG CMD [ARGS...]" >&2; exit 2; }
log=$1; shift
here=$(dirname "$0")
bin=${BIN:-build/bin}
url=${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}
rurl=$url
if [[ $url == udpm://* ]]; then
  "$here/lcm-route.sh" ensure || exit 1
  [[ $url == *recv_buf_size=* ]] || rurl="$url$([[ $url == *\?* ]] && echo '&' || echo '?')recv_buf_size=4194304"
fi
mkdir -p "$(dirname "$log")"
rm -f "$log" "$log.recorder.txt"
prio=(); [[ $(id -u) -eq 0 ]] && prio=(nice -n -5)
"${prio[@]}" "$bin/hc-lcm-record" --lcm-url "$rurl" "$log" 2>"$log.recorder.txt" &
rp=$!
for _ in $(seq 100); do grep -q 'recording to' "$log.recorder.txt" 2>/dev/null && break; sleep 0.05; done
grep -q 'recording to' "$log.recorder.txt" ||
  { echo "lcm-log: hc-lcm-record did not start: $(cat "$log.recorder.txt")" >&2; kill "$rp" 2>/dev/null; exit 1; }
"$@"
rc=$?
sleep 0.2   # let the last datagrams arrive
kill -INT "$rp" 2>/dev/null
if ! wait "$rp" && ((rc == 0)); then rc=1; fi
cat "$log.recorder.txt" >&2
"$bin/lcm2csv" --stats "$log" >&2
st=$?
if ((st != 0)); then
  echo "lcm-log: the recording MISSED messages (column 'missing'): the log is incomplete" >&2
  [[ ${LCM_LOG_STRICT:-0} == 1 && $rc == 0 ]] && rc=1
fi
exit "$rc"
