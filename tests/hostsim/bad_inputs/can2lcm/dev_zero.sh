# can2lcm: /dev/zero as the log: refused
want_exit=1
want_err='not a regular file'
run can2lcm /dev/zero --lcm-url "file://$w/o.lcm?mode=w"
