# hilsim: a 2 MiB scenario (over the 1 MiB bound): refused without parsing it
want_exit=1
want_err='larger than 1048576 bytes'
scenario > "$w/s.toml"
head -c 2097152 /dev/zero | tr "\\0" "#" >> "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
