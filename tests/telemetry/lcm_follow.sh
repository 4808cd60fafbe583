#!/usr/bin/env bash
# lcm_follow.sh: hc-lcm-follow, the host side of the live view of HIL runs, on logs the test
# writes while the tool follows them, with a recorder (hc-lcm-record) on the same udpm:
#   - log A is written in two parts, cut inside an event: the tool waits for the rest; log B
#     (the next run) appears later; log C never appears and is skipped at SIGTERM;
#   - logs D and E grow at the same time (two runners): every event of both is published;
#   - what was recorded is A's events then B's, every field (lcm2csv of the logs themselves is
#     the independent truth: hc-telem-testpub wrote them through hc_telem's file:// writer);
#   - a log that is not an LCM log is refused with its byte offset and exit status 1.
# Runs in a private network namespace as root (unshare -n): no host route is needed or changed.
set -uo pipefail
cd "$(dirname "$0")/../.."
if [[ $(id -u) -eq 0 && -z ${FOLLOW_TEST_INNER:-} ]]; then
  exec env FOLLOW_TEST_INNER=1 unshare -n "$0" "$@"
fi
source tests/tools/tap.sh
B=${BUILD:-build}
BIN=${BIN:-$B/bin}
out=$B/telemetry/lcm-follow
rm -rf "$out"; mkdir -p "$out/src"
check "multicast route on lo" hostsim/telemetry/lcm-route.sh ensure
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'

# The source logs: 200 and 100 steps of every channel (3 events a step).
"$BIN/hc-telem-testpub" --rate 1000 --duration 0.2 --lcm-url "file://$PWD/$out/src/A.lcm?mode=w" >/dev/null 2>&1
"$BIN/hc-telem-testpub" --rate 1000 --duration 0.1 --lcm-url "file://$PWD/$out/src/B.lcm?mode=w" >/dev/null 2>&1
check "source logs written" test -s "$out/src/A.lcm" -a -s "$out/src/B.lcm"
size=$(stat -c %s "$out/src/A.lcm")
cut=$((size / 2 + 7))  # inside an event, not at a boundary

"$BIN/hc-lcm-record" --lcm-url "$url" "$out/recorded.lcm" 2>"$out/recorder.txt" &
rp=$!
for _ in $(seq 100); do grep -q 'recording to' "$out/recorder.txt" 2>/dev/null && break; sleep 0.05; done
"$BIN/hc-lcm-follow" --lcm-url "$url" "$out/A.lcm" "$out/B.lcm" "$out/C.lcm" 2>"$out/follow.txt" &
fp=$!
sleep 0.3                                   # A does not exist yet: the tool waits
head -c "$cut" "$out/src/A.lcm" >"$out/A.lcm"
sleep 0.5                                   # half of A, the last event cut
tail -c +$((cut + 1)) "$out/src/A.lcm" >>"$out/A.lcm"
sleep 0.5
cp "$out/src/B.lcm" "$out/B.lcm"            # the next run's log appears: A is done
sleep 0.5
kill -TERM "$fp"
wait "$fp"
expect_eq "hc-lcm-follow exit status" 0 $?
sleep 0.3
kill -INT "$rp"; wait "$rp"
sed 's/^/    /' "$out/follow.txt"
na=$("$BIN/lcm2csv" --stats "$out/src/A.lcm" 2>/dev/null | awk '$1 ~ /^HC_/ { n += $2 } END { print n + 0 }')
grep -q "A.lcm: $na events published, 0 failed" "$out/follow.txt"
expect_eq "A: every event published ($na)" 0 $?
grep -q "B.lcm: 300 events published, 0 failed" "$out/follow.txt"
expect_eq "B: every event published (300)" 0 $?
grep -q "C.lcm never appeared; skipped" "$out/follow.txt"
expect_eq "C, never written, is skipped" 0 $?

"$BIN/lcm2csv" "$out/recorded.lcm" "$out/rec" 2>/dev/null
for l in A B; do "$BIN/lcm2csv" "$out/src/$l.lcm" "$out/$l" 2>/dev/null; done
for ch in HC_TRUTH HC_CONTROLLER HC_BUS; do
  want=$(cat <(cut -d, -f2- "$out/A/$ch.csv") <(tail -n +2 "$out/B/$ch.csv" | cut -d, -f2-))
  got=$(cut -d, -f2- "$out/rec/$ch.csv" 2>/dev/null)
  if [[ $want == "$got" ]]; then
    pass "$ch: recorded = A's then B's messages ($(($(wc -l <<<"$got") - 1)))"
  else
    fail "$ch: recorded = A's then B's messages" "$(diff <(echo "$want") <(echo "$got") | head -n 3 | cut -c1-100)"
  fi
done

# Two runners: logs D and E grow at the same time (D's first half, all of E, D's second half);
# every event of both is published (a tool that took E's appearance as the end of D would drop
# D's second half).
"$BIN/hc-lcm-record" --lcm-url "$url" "$out/recorded2.lcm" 2>"$out/recorder2.txt" &
rp=$!
for _ in $(seq 100); do grep -q 'recording to' "$out/recorder2.txt" 2>/dev/null && break; sleep 0.05; done
"$BIN/hc-lcm-follow" --lcm-url "$url" "$out/D.lcm" "$out/E.lcm" 2>"$out/follow2.txt" &
fp=$!
head -c "$cut" "$out/src/A.lcm" >"$out/D.lcm"
sleep 0.5
cp "$out/src/B.lcm" "$out/E.lcm"
sleep 0.5
tail -c +$((cut + 1)) "$out/src/A.lcm" >>"$out/D.lcm"
sleep 0.5
kill -TERM "$fp"
wait "$fp"
expect_eq "two logs at once: exit status" 0 $?
sleep 0.3
kill -INT "$rp"; wait "$rp"
grep -q "D.lcm: $na events published, 0 failed" "$out/follow2.txt"
expect_eq "two logs at once: every event of D published ($na)" 0 $?
grep -q "E.lcm: 300 events published, 0 failed" "$out/follow2.txt"
expect_eq "two logs at once: every event of E published (300)" 0 $?
nrec=$("$BIN/lcm2csv" --stats "$out/recorded2.lcm" 2>/dev/null | awk '$1 ~ /^HC_/ { n += $2 } END { print n + 0 }')
expect_eq "two logs at once: the recording holds both" "$((na + 300))" "$nrec"

# Not an LCM log: refused with the byte offset.
head -c 64 /dev/zero >"$out/bad.lcm"
"$BIN/hc-lcm-follow" --lcm-url "$url" "$out/bad.lcm" 2>"$out/bad.txt"
expect_eq "a log without sync words: exit status" 1 $?
grep -q 'bad.lcm: byte 0: no event sync word' "$out/bad.txt"
expect_eq "the error names the byte offset ($(head -n1 "$out/bad.txt"))" 0 $?
"$BIN/hc-lcm-follow" 2>/dev/null
expect_eq "no log given: usage, exit status 2" 2 $?
finish
