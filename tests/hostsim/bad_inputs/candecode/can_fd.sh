# candecode: a CAN FD line: named as such, exit 1
want_exit=1
want_err=':1: a CAN FD frame'
echo "(1700000000.000001) can0 123##311223344" > "$w/a.log"
run candecode -m TORQUE "$w/a.log"
