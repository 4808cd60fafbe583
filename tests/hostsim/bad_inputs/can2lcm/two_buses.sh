# can2lcm: a log of two buses: one bus per log, the other's lines named
want_exit=1
want_err='a frame on vcan1 in a log of vcan0'
printf '(1700000000.000003) vcan0 020#93532C0160F012\n(1700000000.000004) vcan1 020#93532C0160F012\n' > "$w/a.log"
run can2lcm "$w/a.log" --lcm-url "file://$w/o.lcm?mode=w"
