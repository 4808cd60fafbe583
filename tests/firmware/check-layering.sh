#!/usr/bin/env bash
# check-layering.sh NM BAD.o OBJ...: the portable core's objects (OBJ...) may reference only
# each other and the symbols in ALLOWED (libm and memory functions: no I/O, allocation, time or
# system calls), and define no writable data (no globals or statics). BAD.o is a fixture that
# breaks both rules; the check must reject it (so this test can fail). Works with any nm
# (nm, arm-none-eabi-nm). Prints a tap.sh summary.
set -uo pipefail
source "$(dirname "$0")/../tools/tap.sh"
nm_tool=$1 bad_obj=$2; shift 2
ALLOWED=' sinf cosf sincosf sqrtf fabsf tanf atan2f expf logf floorf fmodf memset memcpy memmove '
defined=" $("$nm_tool" --defined-only "$@" 2>/dev/null | awk 'NF == 3 {print $3}' | tr '\n' ' ') "

# check_obj OBJ: prints the violations, exit 1 when there are any
check_obj() {
  local o=$1 bad=() sym data
  while read -r sym; do
    [[ -z $sym ]] && continue
    [[ $ALLOWED == *" $sym "* || $defined == *" $sym "* ]] || bad+=("$sym")
  done < <("$nm_tool" -u "$o" | awk '{print $NF}')
  data=$("$nm_tool" "$o" | awk '$2 ~ /^[BbDdCcGgSs]$/ {print $3}' | tr '\n' ' ')
  ((${#bad[@]})) && echo "references outside the core: ${bad[*]}"
  [[ -n $data ]] && echo "writable data (globals/statics): $data"
  ((${#bad[@]} == 0)) && [[ -z $data ]]
}

for o in "$@"; do
  name=$(basename "$o")
  if [[ ! -f $o ]]; then fail "$name" "missing object $o"; continue; fi
  if msg=$(check_obj "$o"); then pass "$name layering"; else fail "$name layering" "$msg"; fi
done
if msg=$(check_obj "$bad_obj"); then fail "fixture rejected" "the check accepted $bad_obj"
else pass "fixture rejected ($(echo $msg | head -c 120))"; fi
finish
