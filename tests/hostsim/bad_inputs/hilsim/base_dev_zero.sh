# hilsim: a scenario whose base is /dev/zero: refused like the file itself
want_exit=1
want_err='/dev/zero: cannot open scenario file \(not a regular file\)'
{ echo 'base = "/dev/zero"'; scenario; } > "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
