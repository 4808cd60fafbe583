# can2lcm: the input log is positional; --log is unknown: usage error
want_exit=2
want_err='usage: can2lcm'
run can2lcm --log x.log
