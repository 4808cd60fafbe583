# hilsim: a scenario path made of shell text: only ever a path (no shell runs it)
want_exit=1
want_err='cannot open scenario file'
run hilsim --scenario "$w/x';touch PWNED;'\$(touch PWNED).toml" --design lee_yae_example
