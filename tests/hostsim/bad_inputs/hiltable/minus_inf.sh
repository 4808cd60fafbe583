# hiltable: a summary with -inf overshoot (passed --check): not JSON, refused
want_exit=1
want_err=''\''force_overshoot_rel'\'': '\''-inf'\'' is not a JSON value'
printf '{"scenario": "s", "force_overshoot_rel": -inf}\n' > "$w/s.json"
run hiltable --check "$w/s.json"
