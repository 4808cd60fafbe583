# canbudget: a rate that misses the target: exit 1 (2 is for usage errors)
want_exit=1
run canbudget --rate 1100
