# hilsim: 2000 s at a 1 ms control step (2e6 recorded steps, over a GB of records): refused before the run
want_exit=1
want_err='control steps; at most 1e\+06 \(each is recorded\)'
scenario duration_s=2000 "[sim]" "control_step_s = 0.001" "physics_step_s = 0.001" > "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
