# hostsim: no --scenario: exit 2, not CLI11's 106
want_exit=2
want_err='--scenario is required'
run hostsim --out "$w/o" --key-file /dev/null
