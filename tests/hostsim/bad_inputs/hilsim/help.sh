# hilsim: --help: the usage on stdout, exit 0
want_exit=0
want_out='[a-z]'
run hilsim --help
