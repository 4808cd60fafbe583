# hiltable: text after the object: refused
want_exit=1
want_err='text after the closing'
printf '{"a": 1} {"a": 2}\n' > "$w/s.json"
run hiltable --get a "$w/s.json"
