# hiltable: a summary with NaN: not JSON, refused
want_exit=1
want_err=''\''NaN'\'' is not a JSON value'
printf '{"contact_time_s": NaN}\n' > "$w/s.json"
run hiltable --check "$w/s.json"
