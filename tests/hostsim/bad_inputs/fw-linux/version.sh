# fw-linux: --version: one line on stdout, exit 0
want_exit=0
want_out='[a-z]'
run fw-linux --version
