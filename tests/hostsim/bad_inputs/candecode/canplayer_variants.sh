# candecode: what canplayer accepts (padded names, -x's R/T, _<dlc>): decoded, exit 0
want_exit=0
want_err='3 frames of ours on 1 interface\(s\).* 0 bad lines'
printf '(1700000000.000003)   vcan0 020#93532C0160F012 R\n(1700000000.001003)  vcan0  010#19056A180CFED204 T\n(1700000000.001004) vcan0 011#5205DECCFA0018FC_9\n' > "$w/a.log"
run candecode -m TORQUE "$w/a.log"
