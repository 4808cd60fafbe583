# fw-linux: --period-us 2000 for a 1 ms design: refused
want_exit=2
want_err='does not match design lee_yae_example'
run fw-linux --if vcan0 --period-us 2000
