# hilsim: 2000 setpoints (the timeline is quadratic: 20 000 took 2.75 s, 100 000 would take a minute): refused with the bound
want_exit=1
want_err='\[\[setpoint\]\]: 2000 entries; at most 1000'
scenario > "$w/s.toml"
awk 'BEGIN { for (i = 1; i < 2000; i++) printf "[[setpoint]]\nt_s = %.6f\nx_m = 2.0\nz_m = 0.0\n", i * 2e-6 }' >> "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
