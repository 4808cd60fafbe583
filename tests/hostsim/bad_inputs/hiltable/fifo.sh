# hiltable: the summary is a FIFO: refused, no hang
want_exit=1
want_err='not a regular file'
mkfifo "$w/s.json"
run hiltable --check "$w/s.json"
