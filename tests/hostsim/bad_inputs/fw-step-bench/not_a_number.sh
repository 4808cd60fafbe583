# fw-step-bench: STEPS "x" (strtoul read it as 0): a usage error, exit 2
want_exit=2
want_err='STEPS must be a number >= 2400'
run fw-step-bench x
