# hiltable: a key given twice (the last won): refused
want_exit=1
want_err='key '\''crc_errors'\'' given twice'
printf '{"crc_errors": 5, "crc_errors": 0}\n' > "$w/s.json"
run hiltable --check "$w/s.json"
