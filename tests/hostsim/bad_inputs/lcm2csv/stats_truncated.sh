# lcm2csv: --stats on a truncated log (it said 'read stops here', exit 0): exit 1
want_exit=1
want_err='the log is not whole'
lcm_log "$w/a.lcm"
truncate -s -5 "$w/a.lcm"
run lcm2csv --stats "$w/a.lcm"
