# hccmd: an unknown option: exit 2, not a CLI11 code
want_exit=2
want_err='--bogus'
run hccmd --bogus status
