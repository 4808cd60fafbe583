# faulttable: --miss-ms x (was atof: 0): usage error
want_exit=2
want_err='--miss-ms: expected a number'
run faulttable --miss-ms x root case.toml
