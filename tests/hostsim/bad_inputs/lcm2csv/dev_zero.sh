# lcm2csv: /dev/zero as the log (endless): refused
want_exit=1
want_err='not a regular file'
run lcm2csv --stats /dev/zero
