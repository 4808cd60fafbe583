# faulttable: a run summary with -inf: refused like hiltable
want_exit=1
want_err='is not a JSON value'
mkdir -p "$w/r/bad_input_case"
scenario "[[fault]]" "kind = \"crc\"" "t_s = 0.1" "[expect]" "detected_by = [\"crc\"]" \
  "detected_pct_min = 100" "final_mode = \"RUNNING\"" "fault = \"none\"" > "$w/c.toml"
printf '{"peak_force_excursion_n": -inf}\n' > "$w/r/bad_input_case/summary.json"
run faulttable "$w/r" "$w/c.toml"
