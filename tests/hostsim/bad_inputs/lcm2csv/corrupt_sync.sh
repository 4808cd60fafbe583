# lcm2csv: one corrupted sync word (one event silently dropped): named with its offset
want_exit=1
want_err='before the sync word at byte [0-9]+ \(corrupt sync word or data\): skipped'
lcm_log "$w/a.lcm"
python3 - "$w/a.lcm" <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, "rb").read())
i = b.find(b"\xed\xa1\xda\x01", 1)
b[i] = 0
open(p, "wb").write(b)
PY
run lcm2csv -c HC_TRUTH "$w/a.lcm"
