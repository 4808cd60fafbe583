# hostsim-ode-bench: SUBSTEPS "x" (atol read it as 0): a usage error, exit 2
want_exit=2
want_err='SUBSTEPS must be a whole number in 1000..100000000'
run hostsim-ode-bench x
