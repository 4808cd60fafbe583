# hostsim: an unknown option: exit 2, not CLI11's 109
want_exit=2
want_err='--bogus'
run hostsim --scenario x.toml --out o --key-file k --bogus
