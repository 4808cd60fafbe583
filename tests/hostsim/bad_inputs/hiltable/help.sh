# hiltable: --help: usage on stdout, exit 0 (it printed 'cannot open')
want_exit=0
want_out='[a-z]'
run hiltable --help
