#!/usr/bin/env bash
# test_no_shell.sh: no code in the tree hands a string to a shell (can/linux/README.md, "The rule
# for bad input"): no system(), popen(), exec of sh/bash -c or wordexp() in any C/C++ source, and no
# `eval` or `bash -c "$VAR"` of a variable in the shell scripts. Programs start through
# can/linux/hc_spawn (argv); scripts pass paths as arguments.
source tests/tools/tap.sh
srcs=$(git ls-files '*.c' '*.h' '*.cpp' '*.hpp')
# a call, not a word in a comment: the name followed by '(' outside // and /* */ lines
hits=$(grep -nE '(^|[^_a-zA-Z0-9.>])(std::)?(system|popen|wordexp)[[:space:]]*\(' $srcs |
       grep -vE '^[^:]+:[0-9]+:[[:space:]]*(//|/?\*)' || true)
expect_eq "no system()/popen()/wordexp() call in C/C++ sources" "" "$hits"
hits=$(grep -nE 'exec[lv]p?e?[[:space:]]*\([^)]*"(/bin/)?(ba)?sh"' $srcs || true)
expect_eq "no exec of a shell in C/C++ sources" "" "$hits"
# The test harness runs its own files as shell by design, never a user's text: run-suites.sh runs
# the --build command make gives it and re-enters its own functions at nice 19; test_bad_inputs.sh
# reads the want_* lines of its case files (which it also sources: they are scripts).
allowed='^(tests/tools/test_no_shell.sh|tests/tools/run-suites.sh|tests/hostsim/test_bad_inputs.sh):'
scripts=$(git ls-files '*.sh' .ci/run 'tests/vm/*')
hits=$(grep -nE '(^|[;&|[:space:]])eval[[:space:]]|bash -c "\$|sh -c "\$' $scripts | grep -vE "$allowed" || true)
expect_eq "no eval or sh -c of a variable in shell scripts" "" "$hits"
finish
