#!/usr/bin/env bash
# flash.sh ELF: programs ELF into an STM32F4 through OpenOCD and an ST-Link probe:
#   $OPENOCD $OPENOCD_ARGS -c "program ELF verify reset exit"
# OPENOCD (default openocd) and OPENOCD_ARGS (default -f interface/stlink.cfg -f
# target/stm32f4x.cfg) override the tool and the interface/target. Fails with a message naming
# the cause: no image, no openocd, or OpenOCD could not reach a probe / program the board.
set -uo pipefail
elf=${1:?usage: flash.sh ELF}
openocd=${OPENOCD:-openocd}
args=${OPENOCD_ARGS:--f interface/stlink.cfg -f target/stm32f4x.cfg}
if [[ ! -f $elf ]]; then
  echo "make flash: no image $elf (run make mcu first)" >&2; exit 1
fi
if ! command -v "$openocd" >/dev/null 2>&1; then
  echo "make flash: $openocd not found; install it (apt-get install openocd) or set OPENOCD=/path/to/openocd" >&2
  exit 1
fi
log=$(mktemp); trap 'rm -f "$log"' EXIT
# shellcheck disable=SC2086
if "$openocd" $args -c "program $elf verify reset exit" >"$log" 2>&1; then
  tail -n 3 "$log"; exit 0
fi
tail -n 5 "$log" >&2
if grep -qiE 'open failed|no device found|unable to open|LIBUSB' "$log"; then
  echo "make flash: no ST-Link probe answered (OpenOCD: open failed). Attach the probe (lsusb shows 0483:3748 or 0483:374b), power the board, check udev permissions." >&2
else
  echo "make flash: OpenOCD could not program $elf (see its output above)." >&2
fi
exit 1
