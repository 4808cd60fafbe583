# tap.sh: sourced by shell test suites. Provides check NAME CMD..., expect_eq NAME WANT GOT,
# and finish, which prints the cmocka/GoogleTest-style summary run-suites.sh sums.
# A failing check prints what was expected and what was got.
_tap_pass=0 _tap_fail=0 _tap_failed=()
pass() { _tap_pass=$((_tap_pass + 1)); echo "[       OK ] $1"; }
fail() { _tap_fail=$((_tap_fail + 1)); _tap_failed+=("$1"); echo "[  ERROR   ] $1: $2"; }
# check NAME CMD...: passes when CMD exits 0.
check() { local n=$1; shift; if "$@"; then pass "$n"; else fail "$n" "command failed: $*"; fi; }
# expect_eq NAME WANT GOT
expect_eq() { if [[ "$2" == "$3" ]]; then pass "$1"; else fail "$1" "expected '$2', got '$3'"; fi; }
finish() {
  echo "[  PASSED  ] $_tap_pass test(s)."
  if ((_tap_fail)); then
    echo "[  FAILED  ] $_tap_fail test(s), listed below:"
    for t in "${_tap_failed[@]}"; do echo "[  FAILED  ] $t"; done
    exit 1
  fi
  exit 0
}
