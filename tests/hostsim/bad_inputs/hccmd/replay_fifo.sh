# hccmd: the --replay log is a FIFO (would block): refused before the bus is opened
want_exit=1
want_err='r.log: cannot open: not a regular file'
mkfifo "$w/r.log"
run hccmd --if vcan0 --replay "$w/r.log"
