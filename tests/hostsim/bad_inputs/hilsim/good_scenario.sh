# hilsim: the suite's own fixture, unchanged, runs and exits 0 (every other case differs from it by one fault)
want_exit=0
want_out='bad_input_case / lee_yae_example: contact'
scenario > "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
