# lcm2csv: a FIFO as the log: refused, no hang
want_exit=1
want_err='not a regular file'
mkfifo "$w/a.lcm"
run lcm2csv -c HC_BUS "$w/a.lcm"
