# hilsim: the scenario is a FIFO (would block forever): refused before a byte is read
want_exit=1
want_err='cannot open scenario file \(not a regular file\)'
mkfifo "$w/s.toml"
run hilsim --scenario "$w/s.toml" --design lee_yae_example
