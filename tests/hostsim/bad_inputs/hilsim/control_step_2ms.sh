# hilsim: a 2 ms control step for a design made for 1 ms: another loop, refused (it ran with 69 mm x error)
want_exit=1
want_err='control_step_s = 0.002 s, but design '\''lee_yae_example'\'' was designed for ts_s = 0.001 s'
scenario "[sim]" "control_step_s = 0.002" "physics_step_s = 0.0001" > "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
