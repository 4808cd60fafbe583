#!/usr/bin/env bash
# test_bad_inputs.sh: every case of tests/hostsim/bad_inputs/<tool>/*.sh, one bad input each, run
# against the built tool. A case sets `want_exit` (the exit status the tool must give) and
# `want_err` (an extended regex its stderr must match; `want_out` for stdout), makes its inputs in
# "$w" (a fresh folder), and ends with `run TOOL ARGS...`. Every case also checks what holds for
# all: the tool ends within 20 s (no hang), never exits 0 unless want_exit is 0, never reaches a
# shell (no file named PWNED appears anywhere in "$w" or the working folder), and, in the
# sanitized tree, reports no ASan/UBSan error. Fixtures: scenario() prints a valid scenario with
# the lines given as arguments appended or replacing its keys (see below).
set -uo pipefail
cd "$(dirname "$0")/../.."
source tests/tools/tap.sh
BIN=${BIN:-build/bin}
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT

# A valid scenario (hostsim/scenarios/contact_short.toml in spirit: short, default steps), with
# "key = value" overrides for top-level keys or [sim]/[sensors] lines appended.
scenario() {
  local dur=0.3 extra=""
  for a in "$@"; do
    case $a in duration_s=*) dur=${a#duration_s=} ;; *) extra+="$a"$'\n' ;; esac
  done
  cat <<TOML
name = "bad_input_case"
duration_s = $dur
[surface]
z_m = -0.02
[figures]
hold_s = [0.1, 0.2]
slide_s = [0.2, 0.25]
contact_end_s = 0.2
$extra
[[setpoint]]
t_s = 0.0
x_m = 2.0
z_m = 0.0
TOML
}

# An LCM log of a few events, written by the project's test publisher.
lcm_log() { "$BIN/hc-telem-testpub" --rate 1000 --duration 0.005 --lcm-url "file://$1?mode=w" >/dev/null 2>&1; }

for case in tests/hostsim/bad_inputs/*/*.sh; do
  name=${case#tests/hostsim/bad_inputs/}
  w=$root/${name//\//_}
  mkdir -p "$w"
  want_exit="" want_err="" want_out="" want_file=""
  run() {
    local tool=$1
    shift
    [[ $tool == */* ]] || tool=$BIN/$tool  # a script of the tree is named by its path
    timeout 20 "$tool" "$@" >"$w/out" 2>"$w/err" </dev/null
    echo $? >"$w/rc"
  }
  t0=$(date +%s%N)
  ( source "$case" ) >"$w/case.log" 2>&1
  ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  [[ -f $w/rc ]] || { fail "$name" "the case did not run its tool: $(tail -3 "$w/case.log")"; continue; }
  # the case's own expectations come from sourcing it again in this shell (variables only)
  eval "$(grep -E '^(want_exit|want_err|want_out|want_file)=' "$case")"
  rc=$(cat "$w/rc")
  why=""
  [[ $rc == 124 ]] && why+="timed out after 20 s (a hang); "
  [[ $rc == "$want_exit" ]] || why+="exit $rc, want $want_exit; "
  [[ -z $want_err ]] || grep -qE -- "$want_err" "$w/err" || why+="stderr does not match /$want_err/; "
  [[ -z $want_out ]] || grep -qE -- "$want_out" "$w/out" || why+="stdout does not match /$want_out/; "
  [[ -z $want_file ]] || [[ -s $w/$want_file ]] || why+="$want_file was not written; "
  grep -qE 'AddressSanitizer|runtime error:|LeakSanitizer' "$w/err" && why+="sanitizer report; "
  [[ -n $(find "$w" . -maxdepth 2 -name PWNED 2>/dev/null) ]] && why+="a shell ran user text (PWNED exists); "
  if [[ -z $why ]]; then
    pass "$name: exit $rc in $ms ms$( [[ -n $want_err ]] && printf ', %s' "$(head -c 160 "$w/err" | tr '\n' ' ')")"
  else
    fail "$name" "${why}stderr: $(head -c 400 "$w/err" | tr '\n' ' ')"
  fi
  rm -f "$w/rc"
done
finish
