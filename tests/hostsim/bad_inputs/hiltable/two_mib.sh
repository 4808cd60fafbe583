# hiltable: a 2 MiB summary (over the 1 MiB bound): refused
want_exit=1
want_err='larger than 1048576 bytes'
head -c 2097152 /dev/zero > "$w/s.json"
run hiltable "$w/s.json"
