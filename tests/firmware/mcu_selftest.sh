#!/usr/bin/env bash
# mcu_selftest.sh BUILD CROSS: the MCU self-test suite (make mcu-selftest; make test).
#  1. runs the self-test image under QEMU netduinoplus2 (firmware/platform/stm32f4/qemu/
#     run-selftest.sh) and the host build of the same source;
#  2. both must pass their internal checks and exit 0;
#  3. every value must match host vs MCU within RTOL/ATOL (mcu_selftest_compare);
#  4. the instruction counter must be exact on known loops: (loop 2000) - (loop 1000) = 3000;
#  5. prints instructions per region, net of the marker overhead (the empty region);
#  6. a failure injected through the image's command line must come back as exit status 1.
set -uo pipefail
build=${1:-build} cross=${2:-arm-none-eabi-}
source tests/tools/tap.sh
# Tolerance: float32 results of the same source, x86-64 SSE (glibc libm) vs Cortex-M4F VFP
# (newlib libm, fused multiply-add contracted by gcc). See the README for the figures seen.
RTOL=${HC_MCU_RTOL:-2e-5}
ATOL=${HC_MCU_ATOL:-2e-6}
out=$build/mcu/selftest/run
rm -rf "$out"; mkdir -p "$out"

firmware/platform/stm32f4/qemu/run-selftest.sh "$build/mcu/selftest/hinfcontact-selftest.elf" \
  "$build/mcu/qemu/libinsncount.so" "$out" "$cross"
rc=$?
expect_eq "qemu self-test exit status" 0 "$rc"
if ((rc != 0)); then
  echo "--- mcu output (tail):"; tail -n 20 "$out/mcu.txt"
  echo "--- qemu stderr:"; tail -n 20 "$out/qemu-stderr.txt"
fi
# The status path can fail: one injected failure (qemu -append) must exit 1 with that FAIL only.
HC_QEMU_APPEND=hc-inject-failure firmware/platform/stm32f4/qemu/run-selftest.sh \
  "$build/mcu/selftest/hinfcontact-selftest.elf" "$build/mcu/qemu/libinsncount.so" "$out/injected" "$cross"
irc=$?
expect_eq "injected failure: exit status 1 and one FAIL line" "1 c injected.failure" \
  "$irc $(grep ' FAIL ' "$out/injected/mcu.txt" | cut -d' ' -f1-2 | tr '\n' ' ' | sed 's/ $//')"
"$build/bin/mcu-selftest-host" >"$out/host.txt"
expect_eq "host self-test exit status" 0 "$?"

for f in host mcu; do
  bad=$(grep -c ' FAIL ' "$out/$f.txt")
  expect_eq "$f internal checks all ok" 0 "$bad"
  ((bad)) && grep ' FAIL ' "$out/$f.txt"
done
checks_mcu=$(grep -c '^c ' "$out/mcu.txt"); checks_host=$(grep -c '^c ' "$out/host.txt")
expect_eq "same internal checks ran on host and mcu" "$checks_host" "$checks_mcu"

"$build/tests/firmware/mcu_selftest_compare" "$out/host.txt" "$out/mcu.txt" "$RTOL" "$ATOL" >"$out/compare.txt"
crc=$?
cat "$out/compare.txt"
expect_eq "host and mcu values match (rtol $RTOL, atol $ATOL)" 0 "$crc"

# The comparison itself must be able to fail: one value moved by 1e-3 relative is caught.
# Bit 13 of the first value's mantissa flipped: ~1e-3 relative (bash arithmetic; mawk has no xor).
first=$(grep -m1 -n '^v ' "$out/host.txt")
read -r _ key idx bits <<<"${first#*:}"
printf -v moved 'v %s %s 0x%08x' "$key" "$idx" $(( bits ^ 0x2000 ))
sed "${first%%:*}s/.*/$moved/" "$out/host.txt" >"$out/host-perturbed.txt"
"$build/tests/firmware/mcu_selftest_compare" "$out/host-perturbed.txt" "$out/mcu.txt" "$RTOL" "$ATOL" \
  >"$out/compare-perturbed.txt"
expect_eq "comparison catches one value off by ~1e-3 relative" \
  "1 mismatches" "$(grep -o '[0-9]* mismatches' "$out/compare-perturbed.txt")"

region_total() { awk -v r="$1" '$1 == "region" && $2 == r {print $6; exit}' "$out/insn.txt"; }
l1=$(region_total 1); l2=$(region_total 2)
expect_eq "instruction count of known loops: (3*2000+2) - (3*1000+2)" 3000 "$(( ${l2:-0} - ${l1:-0} ))"
ovh=$(region_total 0)
expect_eq "known loop 1000 counted as 3002 + marker overhead ($ovh) + its call (2: mov, bl)" \
  "$(( 3002 + ${ovh:-0} + 2 ))" "${l1:-missing}"

# The table: region name, calls, mean/min/max instructions net of the marker overhead.
echo "instructions per region (QEMU insncount plugin, net of the $ovh-instruction marker overhead):"
awk -v ovh="${ovh:-0}" '
  FNR == NR { if ($1 == "r") name[$2] = $3; next }
  $1 == "region" { r = $2; printf "  %-28s calls %6d  mean %8.1f  min %7d  max %7d\n", \
      (r in name ? name[r] : "region" r), $4, $6 / $4 - ovh, $8 - ovh, $10 - ovh }
' "$out/mcu.txt" "$out/insn.txt" | tee "$out/regions.txt"
grep -E '^i stack' "$out/mcu.txt" | sed 's/^i /  /'
finish
