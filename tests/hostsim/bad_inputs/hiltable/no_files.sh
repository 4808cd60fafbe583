# hiltable: no summary given: a usage error
want_exit=2
want_err='no SUMMARY.json given'
run hiltable --check
