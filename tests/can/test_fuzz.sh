#!/usr/bin/env bash
# test_fuzz.sh: run each libFuzzer target for a bounded time (FUZZ_SECONDS, default 10) from a
# seed corpus of golden frames / log lines. A crash, sanitizer report or property abort fails.
set -uo pipefail
BIN=${BIN:-build/bin}
secs=${FUZZ_SECONDS:-10}
source tests/tools/tap.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/unpack" "$tmp/candump"
# seeds: id (LE), len, data -- the golden frames of test_proto.c
i=0
seed() { printf "$1" > "$tmp/unpack/s$i"; i=$((i + 1)); }
seed '\x10\x00\x88\x19\x05\x6A\x18\x0C\xFE\xD2\x04\x52\x05\xDE\xCC\xFA\x00\x18\xFC'
seed '\x20\x00\x87\x93\x53\x2C\x01\x60\xF0\x12'
seed '\x00\x01\x08\x81\x19\x2A\x01\x15\xCD\x5B\x07'
seed '\x81\x00\x08\xF5\x02\xD4\x30\x0F\x00\x00\x00'
seed '\x11\x01\x08\x09\x2F\x03\x30\xF8\xAF\x0F\x00'
seed '\x01\x01\x08\x84\x23\x78\x56\x34\x12\x0A\xFF'   # CMD_FV
printf '(1700000000.123456) vcan0 123#11223344\n' > "$tmp/candump/a"
printf '(1700000000.000001) vcan0 12345678#00\n' > "$tmp/candump/b"
printf '(0.000001) can0 7ff#aBcD\r\n' > "$tmp/candump/c"
for t in unpack candump; do
  log="$tmp/$t.log"
  "$BIN/fuzz_can_$t" -max_total_time="$secs" -seed=1 -timeout=5 -rss_limit_mb=512 \
    -artifact_prefix="$tmp/" "$tmp/$t" >"$log" 2>&1
  rc=$?
  runs=$(grep -oE 'Done [0-9]+ runs' "$log" | grep -oE '[0-9]+' || echo 0)
  if ((rc == 0)); then
    pass "fuzz_can_$t: $runs runs in ${secs}s, no finding"
  else
    fail "fuzz_can_$t" "exit $rc; last lines:"
    tail -n 30 "$log"
  fi
done
finish
