# hilsim: the scenario is /dev/zero (would grow without bound): refused
want_exit=1
want_err='/dev/zero: cannot open scenario file \(not a regular file\)'
run hilsim --scenario /dev/zero --design lee_yae_example
