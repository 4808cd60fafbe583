# hccmd: the key file is a FIFO (would block): refused before the bus is opened
want_exit=1
want_err='key file .*not a regular file'
mkfifo "$w/k"
run hccmd --key-file "$w/k" arm
