#!/usr/bin/env bash
# test_results.sh: a make test suite (tests/bench.mk passes the bench environment). Runs
# run-bench.sh at a tiny size into $BUILD/bench/test-run (not the real results) and checks that
# results.json is well-formed JSON with every figure the issue names (a number, or null when the
# table says why), that every table row names its command, and that the checker rejects a file
# with a figure missing, a broken file and a figure given as a string.
set -uo pipefail
source tests/tools/tap.sh
BUILD=${BUILD:-build}
out=$BUILD/bench/test-run
rm -rf "$out"
BENCH_HIL=0 BENCH_OUT=$out BENCH_STEPS=4000 BENCH_ODE_SUBSTEPS=2000 BENCH_CODEGEN_RUNS=1 \
  tests/bench/run-bench.sh >"$out.log" 2>&1
expect_eq "run-bench.sh exit status (tiny run; log $out.log)" 0 "$?"
chk=$BUILD/tests/bench/json_check
keys=(mcu_insns_per_step mcu_insns_ctrl_step mcu_insns_arm_model mcu_insns_compensator
      mcu_insns_guard mcu_insns_unpack mcu_insns_pack mcu_cpu_load_1khz_pct mcu_cpu_load_5khz_pct
      mcu_cpu_load_10khz_pct mcu_flash_bytes mcu_ram_bytes mcu_stack_bytes
      host_ns_per_step_p50 host_ns_per_step_p99 host_ns_ctrl_step_p50 host_ns_arm_model_p50
      host_ns_compensator_p50 host_ns_guard_p50 host_ns_unpack_p50 host_ns_pack_p50
      codegen_wall_s codegen_wall_no_plots_s codegen_to_peer_ratio codegen_synthesis_checks_report_plots_s bus_bits_sensor_frame bus_load_1khz bus_max_loop_hz ode_steps_per_s
      hil_lockstep_speed_vm hil_period_err_us_p99 hil_roundtrip_us_p99
      codegen_cpu_s codegen_synthesis_gamma_iteration_s codegen_sampled_synthesis_s
      codegen_reduction_s codegen_verification_s codegen_emission_s codegen_plots_s
      hil_rt_period_err_us_p99_vm mcu_cpi_est_low mcu_cpi_est_high mcu_cycles_est_low mcu_cycles_est_high)
"$chk" "$out/results.json" "${keys[@]}" 2>"$out/check.txt"
rc=$?  # before the message's $(head ...) runs: it would reset $?
expect_eq "results.json well-formed with all ${#keys[@]} figures ($(head -c 200 "$out/check.txt"))" 0 "$rc"
# figures that must be measurable on this machine are numbers, not null
for k in mcu_insns_per_step mcu_flash_bytes mcu_stack_bytes host_ns_per_step_p50 bus_load_1khz ode_steps_per_s; do
  v=$(sed -n "s/^  \"$k\": \(.*\),$/\1/p" "$out/results.json")
  check "$k is a measured number (got '$v')" awk -v v="$v" 'BEGIN { exit !(v ~ /^-?[0-9]+(\.[0-9]+)?$/) }'
done
# the measured figures are plausible against independent bounds: the bus cycle is 2 x 135 + 125
# bits (8n + 47 + floor((34 + 8n - 1) / 4) for n = 8, 8, 7), i.e. 39.5 % of 1 Mbit/s at 1 kHz
expect_eq "bus_load_1khz from the frame formula" "39.50" "$(sed -n 's/^  "bus_load_1khz": \(.*\),$/\1/p' "$out/results.json")"
# one codegen run: its sequential stages are parts of its wall time, so they sum to at most the
# wall time; the synthesis checks run beside them (hinfgen/main.cpp), so they fit in it alone
jv() { sed -n "s/^  \"$1\": \(.*\),$/\1/p" "$out/results.json"; }
sum=0
for k in synthesis_gamma_iteration_s sampled_synthesis_s reduction_s verification_s emission_s plots_s; do
  sum=$(awk -v a="$sum" -v b="$(jv codegen_$k)" 'BEGIN { print a + b }')
done
check "codegen sequential stages ($sum s) fit in the run's wall time ($(jv codegen_wall_s) s)" \
  awk -v s="$sum" -v w="$(jv codegen_wall_s)" 'BEGIN { exit !(s > 0 && s <= w + 0.002) }'
check "codegen synthesis checks ($(jv codegen_synthesis_checks_report_plots_s) s) fit in the run's wall time" \
  awk -v s="$(jv codegen_synthesis_checks_report_plots_s)" -v w="$(jv codegen_wall_s)" 'BEGIN { exit !(s > 0 && s <= w + 0.002) }'
check "codegen without figures is a measured number (got '$(jv codegen_wall_no_plots_s)')" \
  awk -v v="$(jv codegen_wall_no_plots_s)" 'BEGIN { exit !(v ~ /^[0-9]+(\.[0-9]+)?$/ && v > 0) }'
nocmd=$(awk -F'\t' '$6 == "" { n++ } END { print n + 0 }' "$out/rows.tsv")
expect_eq "every row names its command" 0 "$nocmd"
nullwhy=$(awk -F'\t' '$2 == "null" && ($5 == "" || $5 == "-") { n++ } END { print n + 0 }' "$out/rows.tsv")
expect_eq "every unmeasured figure says why" 0 "$nullwhy"
rows=$(wc -l <"$out/rows.tsv"); trows=$(grep '^| [a-z]' "$out/table.md" | grep -vc '^| figure |')
expect_eq "the printed table has one line per figure" "$rows" "$trows"
# the cycle estimate from the instruction mix: every Cortex-M4 instruction takes at least one
# cycle, so 1 <= CPI low <= CPI high; and cycle-estimate.sh on a profile of known instructions
# (the probe table's `bx lr`: a taken branch, 1 + P with P = 1 low, 3 high)
lo=$(jv mcu_cpi_est_low) hi=$(jv mcu_cpi_est_high)
check "instruction-mix CPI 1 <= low ($lo) <= high ($hi) < 4" \
  awk -v l="$lo" -v h="$hi" 'BEGIN { exit !(l + 0 >= 1 && l + 0 <= h + 0 && h + 0 < 4) }'
elf=$BUILD/mcu/selftest/hinfcontact-selftest.elf
pt=$(${CROSS:-arm-none-eabi-}nm "$elf" | awk '$3 == "hc_probe_table" { print $1 }')
printf '0x%s 10\nopens 2\n' "$pt" >"$out/known-mix.txt"
expect_eq "cycle-estimate of 10 x bx lr over 2 entries" "mcu_cycle_est_low 10.0 cycles mcu_cycle_est_high 20.0 cycles" \
  "$(tests/bench/cycle-estimate.sh "$elf" "$out/known-mix.txt" 2>&1 | head -n 2 | tr '\n' ' ' | sed 's/ $//')"
printf '0x1 5\nopens 1\n' >"$out/bad-mix.txt"
tests/bench/cycle-estimate.sh "$elf" "$out/bad-mix.txt" >/dev/null 2>&1
expect_eq "cycle-estimate rejects an address outside the image" 3 "$?"
# the checker can fail
grep -v '"ode_steps_per_s":' "$out/results.json" >"$out/missing.json"
"$chk" "$out/missing.json" "${keys[@]}" 2>/dev/null
expect_eq "checker rejects a missing figure" 1 "$?"
sed '0,/"bus_load_1khz": \([^,]*\),/s//"bus_load_1khz": "\1",/' "$out/results.json" >"$out/string.json"
"$chk" "$out/string.json" "${keys[@]}" 2>/dev/null
expect_eq "checker rejects a figure given as a string" 1 "$?"
head -c 300 "$out/results.json" >"$out/cut.json"
"$chk" "$out/cut.json" 2>/dev/null
expect_eq "checker rejects a truncated file" 1 "$?"
finish
