#!/usr/bin/env bash
# run-selftest.sh ELF PLUGIN OUTDIR [CROSS]: runs the self-test image on QEMU's netduinoplus2
# (STM32F405) with semihosting and the insncount plugin, under a timeout so a hung image fails.
# Writes OUTDIR/mcu.txt (the semihosting output), OUTDIR/insn.txt (plugin counts) and
# OUTDIR/qemu-stderr.txt (everything else QEMU said); exits with the image's status
# (SYS_EXIT_EXTENDED), 124 on timeout. HC_QEMU_APPEND, if set, becomes the program's command
# line (-append; the image reads it with SYS_GET_CMDLINE).
set -uo pipefail
elf=$1 plugin=$2 out=$3 cross=${4:-arm-none-eabi-}
timeout_s=${HC_QEMU_TIMEOUT_S:-60}
mkdir -p "$out"
table=$("${cross}nm" "$elf" | awk '$3 == "hc_probe_table" {print "0x" $1}')
if [[ -z "$table" ]]; then
  echo "run-selftest: no hc_probe_table symbol in $elf" >&2
  exit 2
fi
# Semihosting output goes to QEMU's stderr; a chardev would mix it with nothing else, but
# Debian's 7.2 accepts chardev= only with target=native too, so stderr it is, and QEMU's own
# diagnostics are told apart by the self-test's line prefixes (v/c/r/i).
timeout "$timeout_s" qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native \
  -plugin "$plugin,table=$table,entries=32,out=$out/insn.txt" \
  -kernel "$elf" ${HC_QEMU_APPEND:+-append "$HC_QEMU_APPEND"} 2>"$out/stderr-all.txt" >/dev/null
rc=$?
grep -aE '^[vcri] ' "$out/stderr-all.txt" >"$out/mcu.txt"
grep -avE '^[vcri] ' "$out/stderr-all.txt" >"$out/qemu-stderr.txt"
exit $rc
