#!/bin/sh
# gen-registry.sh NAME...: writes to stdout the C table of the generated designs NAME... (each
# defined as `const hc_design <NAME>_design` in $(BUILD)/gen/<NAME>/compensator.c) for
# hc_design_registry.h. Deterministic: no timestamps; the banner carries a hash of the content.
set -eu
body=$(
  for n in "$@"; do echo "#include \"$n/compensator.h\""; done
  echo
  echo "const hc_design_entry hc_design_registry[] = {"
  for n in "$@"; do echo "    {\"$n\", &${n}_design},"; done
  [ $# -gt 0 ] || echo "    {0, 0},"
  echo "};"
  echo "const unsigned hc_design_registry_n = $#u;"
)
hash=$(printf '%s\n' "$body" | sha256sum | cut -c1-16)
cat <<HDR
/* GENERATED FILE, do not edit.
 * tool: firmware/platform/linux/gen-registry.sh (registry format 1)
 * source: make variable DESIGNS = "$*"
 * content hash (sha256, first 16 hex digits): $hash
 */
#include "hc_design_registry.h"
HDR
printf '%s\n' "$body"
