# hccmd: the --replay log is not a candump log: its line is named, before the bus is opened
want_exit=1
want_err='r.log:1: '
printf 'this is not a candump line\n' >"$w/r.log"
run hccmd --if vcan0 --replay "$w/r.log"
