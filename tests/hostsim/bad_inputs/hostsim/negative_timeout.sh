# hostsim: a negative lockstep timeout (every step a miss): out of its range, a usage error
want_exit=2
want_err='--timeout-s: Value -1 not in range'
run hostsim --scenario x.toml --out o --key-file k --timeout-s -1
