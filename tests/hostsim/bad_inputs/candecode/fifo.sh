# candecode: a FIFO as the log: refused, no hang (stdin is '-')
want_exit=1
want_err='not a regular file'
mkfifo "$w/a.log"
run candecode -m TORQUE "$w/a.log"
