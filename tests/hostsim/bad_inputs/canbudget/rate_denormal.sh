# canbudget: a loop rate of 1e-320 Hz (it said 'met'): refused
want_exit=2
want_err='--rate: expected a loop rate \[Hz\] in \[1, 100000\], got '\''1e-320'\'''
run canbudget --rate 1e-320
