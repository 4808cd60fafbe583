# canbudget: a 0 % target: refused
want_exit=2
want_err='--target: expected a bus load'
run canbudget --target 0
