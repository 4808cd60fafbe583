# fw-linux: an unknown option: usage error, exit 2
want_exit=2
want_err='usage: fw-linux'
run fw-linux --bogus
