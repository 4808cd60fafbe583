# lcm2csv: one argument: a usage error, exit 2
want_exit=2
want_err='usage: lcm2csv'
run lcm2csv onlyone
