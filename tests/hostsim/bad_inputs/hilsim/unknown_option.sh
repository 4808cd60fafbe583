# hilsim: an unknown option: a usage error, exit 2 (not a CLI11 code)
want_exit=2
want_err='--bogus'
run hilsim --scenario x.toml --design d --bogus
