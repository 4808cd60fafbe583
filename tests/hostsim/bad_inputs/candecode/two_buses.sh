# candecode: a log of two buses (every frame of the second was a repeated counter): one E2E state per interface
want_exit=0
want_err='frames of ours on 2 interface\(s\).* 0 frames failing E2E'
printf '(1700000000.000003) vcan0 020#93532C0160F012\n(1700000000.000004) vcan1 020#93532C0160F012\n' > "$w/a.log"
run candecode -m TORQUE "$w/a.log"
