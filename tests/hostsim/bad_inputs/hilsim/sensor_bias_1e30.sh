# hilsim: an absurd force sensor bias (drove the run to inf with exit 0): out of the sensor's range
want_exit=1
want_err=''\''f_bias_n'\'' entry 1e\+30 is out of range \[-300, 300\]'
scenario "[sensors]" "f_bias_n = [0.0, 1e30]" > "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
