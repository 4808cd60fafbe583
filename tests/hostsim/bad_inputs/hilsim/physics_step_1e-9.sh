# hilsim: a physics step of 1 ns (1e9 ODE steps per simulated second): refused at the gate
want_exit=1
want_err='physics_step_s'\'' = 1e-09 is out of range \[1e-06, 0.001\]'
scenario "[sim]" "physics_step_s = 1e-9" > "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
