# fw-step-bench: --help: usage on stdout, exit 0 (it was a usage error, exit 2)
want_exit=0
want_out='usage: fw-step-bench'
run fw-step-bench --help
