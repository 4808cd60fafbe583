# hostsim: the scenario is a FIFO: refused before any CAN is opened
want_exit=1
want_err='not a regular file'
mkfifo "$w/s.toml"
run hostsim --scenario "$w/s.toml" --out "$w/o" --key-file /dev/null
