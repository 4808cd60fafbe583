# hilsim: an hour at a 10 us physics step (3.6e8 ODE steps, hours of hilsim): over the work bound, refused before the run
want_exit=1
want_err='physics steps; at most 1e\+07'
scenario duration_s=3600 "[sim]" "physics_step_s = 1e-5" > "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
