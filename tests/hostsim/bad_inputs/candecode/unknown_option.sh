# candecode: an unknown option: usage error, exit 2
want_exit=2
want_err='unknown option '\''--bogus'\'''
run candecode --bogus
