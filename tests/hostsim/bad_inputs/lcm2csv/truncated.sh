# lcm2csv: a log cut in half (exit 0, no word): the events before the cut, then exit 1
want_exit=1
want_err='cut short \(truncated log\)'
lcm_log "$w/a.lcm"
truncate -s $(( $(stat -c %s "$w/a.lcm") / 2 + 3 )) "$w/a.lcm"
run lcm2csv -c HC_TRUTH "$w/a.lcm"
