#!/usr/bin/env bash
# mcu_image.sh BUILD CROSS ELF...: checks of the Cortex-M4F flash images, from the files alone
# (readelf/nm/objdump of the cross binutils), against the memory map of RM0090 and the rules of
# firmware/platform/stm32f4/README.md:
#  - the vector table sits at 0x08000000: word 0 = _estack, word 1 = Reset_Handler | 1 (Thumb),
#    and the CAN1 RX0 (IRQ 20), CAN1 SCE (22) and TIM2 (28) slots hold their handlers;
#  - Reset_Handler enables the FPU (CPACR = 0xE000ED88, then DSB/ISB) before its first call and
#    before any FP instruction;
#  - no heap (malloc, _sbrk, free absent) and no semihosting (no hc_semihost_, no BKPT);
#  - the real core and glue are linked (hc_ctrl_step, hc_app_step, hc_comp_update);
#  - the .bin is exactly the flash extent; the step's stack depth (-fcallgraph-info) fits;
#  - and the link itself refuses malloc (a probe object that calls it must fail to link).
set -uo pipefail
build=$1 cross=$2; shift 2
source tests/tools/tap.sh
dir=firmware/platform/stm32f4
tmp=$build/mcu/test/image-check; mkdir -p "$tmp"

sym() { "${cross}nm" "$1" | awk -v s="$2" '$3 == s {print "0x" $1; exit}'; }
word() { # word ELF ADDR: the little-endian 32-bit word at ADDR in .isr_vector
  "${cross}objdump" -s -j .isr_vector --start-address="$2" --stop-address=$(( $2 + 4 )) "$1" |
    awk '/^ [0-9a-f]+ / {b = $2; printf "0x%s%s%s%s\n", substr(b,7,2), substr(b,5,2), substr(b,3,2), substr(b,1,2); exit}'
}

for elf in "$@"; do
  n=$(basename "$elf" .elf)
  if [[ ! -f $elf ]]; then fail "$n: image exists" "missing $elf"; continue; fi
  pass "$n: image exists"
  "$dir/size-report.sh" "${cross}size" "$elf"
  vt=$("${cross}objdump" -h "$elf" | awk '$2 == ".isr_vector" {print "0x" $4; exit}')
  expect_eq "$n: vector table at 0x08000000" $((0x08000000)) $((vt))
  expect_eq "$n: vector 0 = _estack" "$(( $(sym "$elf" _estack) ))" "$(( $(word "$elf" 0x08000000) ))"
  expect_eq "$n: vector 1 = Reset_Handler | 1" "$(( $(sym "$elf" Reset_Handler) | 1 ))" \
    "$(( $(word "$elf" 0x08000004) ))"
  for slot in "20 CAN1_RX0_IRQHandler" "22 CAN1_SCE_IRQHandler" "28 TIM2_IRQHandler"; do
    read -r irq handler <<<"$slot"
    expect_eq "$n: IRQ $irq -> $handler" "$(( $(sym "$elf" "$handler") | 1 ))" \
      "$(( $(word "$elf" $(( 0x08000000 + 4 * (16 + irq) ))) ))"
  done
  "${cross}objdump" -d --no-show-raw-insn "$elf" |
    awk '/^[0-9a-f]+ <Reset_Handler>:/ {on = 1; next} on && /^$/ {exit} on' >"$tmp/$n-reset.txt"
  first_bl=$(grep -n -m1 -E '\sbl\s' "$tmp/$n-reset.txt" | cut -d: -f1)
  first_isb=$(grep -n -m1 -E '\sisb' "$tmp/$n-reset.txt" | cut -d: -f1)
  first_vfp=$(grep -n -m1 -E '\sv[a-z]+' "$tmp/$n-reset.txt" | cut -d: -f1)
  check "$n: Reset_Handler loads CPACR (0xE000ED88)" grep -qi 'e000ed88' "$tmp/$n-reset.txt"
  check "$n: FPU enabled (ISB) before the first call" test "${first_isb:-999}" -lt "${first_bl:-0}"
  check "$n: no FP instruction in Reset_Handler before the enable" test "${first_vfp:-999}" -gt "${first_isb:-999}"
  heap=$("${cross}nm" "$elf" | awk '$3 ~ /^(malloc|_malloc_r|free|_free_r|calloc|realloc|_sbrk|_sbrk_r)$/ {print $3}' | tr '\n' ' ')
  expect_eq "$n: no heap functions linked" "" "$heap"
  semi=$("${cross}nm" "$elf" | grep -c ' hc_semihost_')
  bkpt=$("${cross}objdump" -d "$elf" | grep -c -E '\sbkpt')
  expect_eq "$n: no semihosting (symbols, BKPT)" "0 0" "$semi $bkpt"
  for s in hc_ctrl_step hc_app_step hc_comp_update hc_arm_evaluate hc_can_unpack_sensor hc_bxcan_rx0_isr; do
    check "$n: links $s" test -n "$(sym "$elf" "$s")"
  done
  "${cross}objcopy" -O binary "$elf" "$tmp/$n.bin"
  lma=$("${cross}objdump" -h "$elf" | awk '$2 == ".data" {print "0x" $5; exit}')
  dsz=$("${cross}objdump" -h "$elf" | awk '$2 == ".data" {print "0x" $3; exit}')
  expect_eq "$n: .bin is the flash extent (.data load end - 0x08000000)" \
    "$(( lma + dsz - 0x08000000 ))" "$(stat -c %s "$tmp/$n.bin")"
done

# Stack depth of the step, from the cross objects' call graphs.
mapfile -t ci < <(find "$build/mcu/obj" -name '*.ci' -not -path '*selftest*' -not -path '*qemu*')
if "$dir/stack-depth.sh" hc_app_step "${ci[@]}" >"$tmp/stack.txt"; then
  cat "$tmp/stack.txt"
  depth=$(awk '/^stack depth/ {print $5; exit}' "$tmp/stack.txt")
  check "step stack depth ($depth bytes) well inside the 8 KiB stack" test "${depth:-99999}" -lt 4096
  uncounted=$(grep 'not counted (no .ci' "$tmp/stack.txt" | tr ' ' '\n' | grep -E '^hc_' | tr '\n' ' ')
  expect_eq "every project function on the step's path has a call graph (.ci)" "" "$uncounted"
else
  cat "$tmp/stack.txt"; fail "step stack depth computed" "stack-depth.sh failed"
fi

# make flash's script fails clearly: without openocd, and (here) without a probe.
out=$(OPENOCD=/nonexistent/openocd "$dir/flash.sh" "$1" 2>&1); rc=$?
check "flash: clear error without openocd" test "$rc" -ne 0 -a -n "$(grep 'not found; install it' <<<"$out")"
if command -v openocd >/dev/null 2>&1 && ! lsusb 2>/dev/null | grep -qiE '0483:37(48|4b)'; then
  out=$("$dir/flash.sh" "$1" 2>&1); rc=$?
  check "flash: clear error without a probe" test "$rc" -ne 0 -a -n "$(grep 'no ST-Link probe answered' <<<"$out")"
fi

# The heap guard: an object that calls malloc must not link.
printf '#include <stdlib.h>\nint main(void) { return malloc(4) != 0; }\nvoid hc_stm32_fault(void) {}\nvoid hc_stm32_halt(void) {}\n' >"$tmp/uses_malloc.c"
"${cross}gcc" -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 --specs=nano.specs -O2 \
  -c "$tmp/uses_malloc.c" -o "$tmp/uses_malloc.o"
if "${cross}gcc" -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 --specs=nano.specs \
    -nostartfiles -T "$dir/stm32f405.ld" -Wl,--gc-sections "$build/mcu/obj/$dir/startup.o" \
    "$tmp/uses_malloc.o" -o "$tmp/uses_malloc.elf" 2>"$tmp/uses_malloc.log"; then
  fail "a malloc user does not link" "it linked"
else
  pass "a malloc user does not link ($(grep -o -m1 -E 'heap allocation[^"]*|undefined reference to .?_sbrk.?' "$tmp/uses_malloc.log"))"
fi
finish
