#!/usr/bin/env bash
# size-report.sh SIZE ELF: flash and RAM use of an image, from `SIZE -A` (section sizes).
#   flash = .isr_vector + .text + .ARM.extab + .ARM.exidx + .data (its load image)
#   RAM   = .stack + .data + .bss      (no heap: the linker script reserves none)
set -euo pipefail
size=$1 elf=$2
[[ -f "$elf" ]] || { echo "size-report: no image $elf" >&2; exit 1; }
"$size" -A "$elf" | awk -v elf="$elf" '
  $1 == ".isr_vector" || $1 == ".text" || $1 ~ /^\.ARM\./ { flash += $2 }
  $1 == ".data" { flash += $2; ram += $2; data = $2 }
  $1 == ".bss" { ram += $2; bss = $2 }
  $1 == ".stack" { ram += $2; stack = $2 }
  END {
    printf "%s:\n  flash %7d bytes of 1048576 (%.1f %%)\n  RAM   %7d bytes of  131072 (%.1f %%): stack %d, .data %d, .bss %d\n",
      elf, flash, 100.0 * flash / 1048576, ram, 100.0 * ram / 131072, stack, data, bss
  }'
