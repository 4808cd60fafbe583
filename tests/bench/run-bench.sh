#!/usr/bin/env bash
# run-bench.sh: the benchmarks of `make bench` (tests/bench.mk passes the environment below).
# Runs each benchmark once, prints one table (figure | value | unit | target | met? | command)
# and writes the same figures to $BUILD/bench/results.json (no Python: awk/printf).
#   BUILD CROSS SPEC              as in the Makefile
#   BENCH_STEPS                   host control steps (>= 1e6 for the issue's figure)
#   BENCH_ODE_SUBSTEPS            ODE substeps
#   BENCH_CODEGEN_RUNS            hinfgen runs (median)
#   BENCH_SIZE_ELF                image measured by arm-none-eabi-size
#   BENCH_CI_DIR                  -fcallgraph-info=su output of the image (firmware/mcu.mk)
#   BENCH_OUT                     output folder [$BUILD/bench]
#   BENCH_CPI                     cycles per instruction assumed for the CPU-load rows [1.5; the
#                                 instruction-mix estimate rows give the range it sits in]
#   BENCH_RT_WALL_S               wall length of the realtime HIL run [60]
#   BENCH_PEER_PYTHON             a Python with python-control and slycot, for the reference peer
#                                 of hinfgen's speed [python3]
# A figure that cannot be measured here is written as null with the reason, never made up.
set -uo pipefail
BUILD=${BUILD:-build} CROSS=${CROSS:-arm-none-eabi-} SPEC=${SPEC:-codegen/specs/lee_yae_example.toml}
steps=${BENCH_STEPS:-1000000} ode_n=${BENCH_ODE_SUBSTEPS:-200000} cg_runs=${BENCH_CODEGEN_RUNS:-5}
out=${BENCH_OUT:-$BUILD/bench} cpi=${BENCH_CPI:-1.5} fcpu=168000000
size_elf=${BENCH_SIZE_ELF:-$BUILD/mcu/selftest/hinfcontact-selftest.elf}
ci_dir=${BENCH_CI_DIR:-$BUILD/mcu/obj} peer_py=${BENCH_PEER_PYTHON:-python3}
bin=$BUILD/bin
mkdir -p "$out"
rows=$out/rows.tsv json=$out/results.json
: >"$rows"
failures=0

# row KEY VALUE UNIT TARGET MET COMMAND: one figure (VALUE "null" + MET = the reason when not
# measured).
row() { printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" "$6" >>"$rows"; }
# met VALUE OP LIMIT: "yes"/"NO" (awk float comparison)
met() { awk -v v="$1" -v l="$3" -v op="$2" 'BEGIN { ok = (op == "<=") ? v <= l : (op == "<") ? v < l : v >= l; print ok ? "yes" : "NO" }'; }
# kv FILE KEY: the value of "KEY VALUE UNIT" lines
kv() { awk -v k="$2" '$1 == k { print $2; exit }' "$1"; }
calc() { awk "BEGIN { printf \"$1\", $2 }"; }

# ---- MCU: instructions per region under QEMU (the self-test image and its insncount plugin) ----
elf=$BUILD/mcu/selftest/hinfcontact-selftest.elf plugin=$BUILD/mcu/qemu/libinsncount.so
mcu_cmd="firmware/platform/stm32f4/qemu/run-selftest.sh $elf $plugin $out/mcu"
rm -rf "$out/mcu"
if firmware/platform/stm32f4/qemu/run-selftest.sh "$elf" "$plugin" "$out/mcu" "$CROSS"; then
  # net instructions per region: total/calls - the empty region's marker overhead
  awk 'FNR == NR { if ($1 == "r") name[$2] = $3; next }
       $1 == "region" && $2 == 0 { ovh = $6 }
       $1 == "region" { n[$2] = (($2 in name) ? name[$2] : "region" $2); mean[$2] = $6 / $4; mx[$2] = $10 }
       END { for (r in n) printf "%s %.1f %d\n", n[r], mean[r] - ovh, mx[r] - ovh }' \
    "$out/mcu/mcu.txt" "$out/mcu/insn.txt" >"$out/mcu/regions.txt"
  reg() { awk -v r="$1" -v c="$2" '$1 == r { print $c; exit }' "$out/mcu/regions.txt"; }
  # the design the replayed sequence ran (the recorder writes its name into the generated source)
  design=$(sed -n 's/^const char hc_st_sequence_design\[\] = "\(.*\)";/\1/p' "$BUILD/mcu/gen/st_sequence.c")
  full=$(reg 'full_step(unpack+ctrl.step+pack)' 2)
  row mcu_insns_per_step "$full" insn "<= 1500" "$(met "$full" '<=' 1500)" "$mcu_cmd (mean; design: $design)"
  row mcu_insns_per_step_max "$(reg 'full_step(unpack+ctrl.step+pack)' 3)" insn "-" "-" "$mcu_cmd (max)"
  row mcu_insns_ctrl_step "$(reg 'ctrl.step(RUNNING)' 2)" insn "-" "-" "$mcu_cmd (hc_ctrl_step RUNNING)"
  row mcu_insns_arm_model "$(reg arm.evaluate 2)" insn "-" "-" "$mcu_cmd (hc_arm_evaluate)"
  row mcu_insns_compensator "$(reg 'comp.output+update' 2)" insn "-" "-" "$mcu_cmd (hc_comp output+update)"
  row mcu_insns_guard "$(reg 'ctrl.step(DISABLED:guard+zero)' 2)" insn "-" "-" "$mcu_cmd (step while DISABLED)"
  row mcu_insns_unpack "$(reg 'can.unpack_sensor+map(2_frames)' 2)" insn "-" "-" "$mcu_cmd (2 sensor frames)"
  row mcu_insns_pack "$(reg 'can.pack_torque' 2)" insn "-" "-" "$mcu_cmd (torque frame)"
  # cycles from the measured instruction mix of the full step (tests/bench/insnmix.c profiles
  # its region, tests/bench/cycle-estimate.sh costs each executed instruction with the
  # Cortex-M4 TRM timings, low and high ends of the pipeline-refill and load-pairing range)
  mix_plugin=$BUILD/bench/tools/libinsnmix.so
  table=$("${CROSS}nm" "$elf" | awk '$3 == "hc_probe_table" {print "0x" $1}')
  fr=$(awk '$1 == "r" && $3 == "full_step(unpack+ctrl.step+pack)" { print $2; exit }' "$out/mcu/mcu.txt")
  mix_cmd="qemu-system-arm -M netduinoplus2 ... -plugin $mix_plugin,region=$fr -kernel $elf; tests/bench/cycle-estimate.sh $elf $out/mcu/mix.txt"
  if [[ -f $mix_plugin && -n $table && -n $fr ]] &&
     timeout 120 qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none \
       -semihosting-config enable=on,target=native \
       -plugin "$mix_plugin,table=$table,entries=32,region=$fr,out=$out/mcu/mix.txt" \
       -kernel "$elf" >/dev/null 2>"$out/mcu/mix-stderr.txt" &&
     tests/bench/cycle-estimate.sh "$elf" "$out/mcu/mix.txt" "$CROSS" >"$out/mcu/cycles.txt"; then
    cpi_lo=$(kv "$out/mcu/cycles.txt" mcu_cpi_est_low) cpi_hi=$(kv "$out/mcu/cycles.txt" mcu_cpi_est_high)
    mixs=$(awk '$1 ~ /^mcu_mix_/ { sub(/^mcu_mix_/, "", $1); printf "%s%s %.1f%%", (n++ ? ", " : ""), $1, 100 * $2 }' "$out/mcu/cycles.txt")
    row mcu_cycles_est_low "$(kv "$out/mcu/cycles.txt" mcu_cycle_est_low)" cycles "-" "-" "$mix_cmd (per full step; mix: $mixs)"
    row mcu_cycles_est_high "$(kv "$out/mcu/cycles.txt" mcu_cycle_est_high)" cycles "-" "-" "$mix_cmd (per full step)"
    row mcu_cpi_est_low "$cpi_lo" cycles/insn "-" "-" "$mix_cmd (zero wait states, pipeline refill 1, loads paired)"
    row mcu_cpi_est_high "$cpi_hi" cycles/insn "-" "-" "$mix_cmd (refill 3, every conditional branch taken, no load pairing)"
  else
    cpi_lo="" cpi_hi=""
    row mcu_cpi_est_low null cycles/insn "-" "instruction-mix run failed (see $out/mcu/mix-stderr.txt)" "$mix_cmd"
    failures=$((failures + 1))
  fi
  for hz in 1000 5000 10000; do
    load=$(calc '%.2f' "100 * $full * $cpi * $hz / $fcpu")
    tgt="-"; ok="-"
    [[ $hz == 10000 ]] && { tgt="< 10"; ok=$(awk -v v="$load" 'BEGIN { print v < 10 ? "yes" : "NO" }'); }
    row "mcu_cpu_load_$((hz / 1000))khz_pct" "$load" "%" "$tgt" "$ok" "mcu_insns_per_step x CPI $cpi x $hz Hz / 168 MHz (CPI $cpi: inside the estimated ${cpi_lo:-?}..${cpi_hi:-?})"
  done
  # the same load at the ends of the estimated CPI range
  if [[ -n $cpi_lo ]]; then
    for end in low high; do
      c=$([[ $end == low ]] && echo "$cpi_lo" || echo "$cpi_hi")
      load=$(calc '%.2f' "100 * $full * $c * 10000 / $fcpu")
      row "mcu_cpu_load_10khz_pct_est_$end" "$load" "%" "< 10" "$(awk -v v="$load" 'BEGIN { print v < 10 ? "yes" : "NO" }')" "mcu_insns_per_step x mcu_cpi_est_$end x 10000 Hz / 168 MHz"
    done
  fi
  painted=$(awk '$1 == "i" && $2 == "stack.used_bytes" { print $3 }' "$out/mcu/mcu.txt")
  row mcu_stack_painted_bytes "$painted" B "-" "-" "$mcu_cmd (painted high-water of the whole self-test)"
else
  rc=$?
  for k in mcu_insns_per_step mcu_insns_ctrl_step; do row $k null insn "<= 1500" "QEMU self-test failed (exit $rc)" "$mcu_cmd"; done
  failures=$((failures + 1))
fi

# ---- MCU: flash and RAM of the image, stack depth of the step ------------------------------------
size_cmd="${CROSS}size -A $size_elf"
if [[ -f $size_elf ]]; then
  read -r flash ram stack <<<"$("${CROSS}size" -A "$size_elf" | awk '
    $1 == ".isr_vector" || $1 == ".text" || $1 == ".rodata" || $1 == ".ARM.extab" || $1 == ".ARM.exidx" { f += $2 }
    $1 == ".data" { f += $2; r += $2 } $1 == ".bss" { r += $2 } $1 == ".stack" { r += $2; s = $2 }
    END { print f + 0, r + 0, s + 0 }')"
  what="flash image"; judged=1
  [[ $size_elf == *selftest* ]] && { what="SELF-TEST image (test code + 1200-step sequence; the flash image is not on main yet)"; judged=0; }
  [[ $size_elf == *-pi.elf ]] && what="flash image with the self-test PI design"
  ok_f=$(met "$flash" '<=' 32768) ok_r=$(met "$ram" '<=' 8192)
  ((judged)) || { ok_f="not judged: $what"; ok_r="$ok_f"; }
  row mcu_flash_bytes "$flash" B "<= 32768" "$ok_f" "$size_cmd (.isr_vector+.text+.rodata+.ARM.ex*+.data)"
  row mcu_ram_bytes "$ram" B "<= 8192" "$ok_r" "$size_cmd (.stack $stack + .data + .bss; no heap)"
  row mcu_ram_static_bytes "$((ram - stack))" B "-" "-" "$size_cmd (.data + .bss)"
else
  row mcu_flash_bytes null B "<= 32768" "no image $size_elf" "$size_cmd"
  row mcu_ram_bytes null B "<= 8192" "no image $size_elf" "$size_cmd"
fi
# worst static stack depth of the product's step (firmware/mcu.mk builds with -fstack-usage
# -fcallgraph-info=su; firmware/platform/stm32f4/stack-depth.sh walks the call graph): the
# receive path (hc_app_rx: pairing + unpack) and the step (hc_app_step: law + pack + send) run
# one after the other from the main loop, so the step needs the larger of the two.
mapfile -t cis < <(find "$ci_dir" -name '*.ci' 2>/dev/null | sort)
sd_cmd="firmware/platform/stm32f4/stack-depth.sh ROOT \$(find $ci_dir -name '*.ci')"
worst=null wpath="no .ci files under $ci_dir"
: >"$out/stack.txt"
for r in hc_app_rx hc_app_step; do
  ((${#cis[@]})) || break
  if firmware/platform/stm32f4/stack-depth.sh "$r" "${cis[@]}" >>"$out/stack.txt" 2>&1; then
    d=$(sed -n "s/^stack depth of $r: \([0-9]*\) bytes.*/\1/p" "$out/stack.txt")
    if [[ $worst == null ]] || ((d > worst)); then
      worst=$d wpath="$r: $(grep -A1 "^stack depth of $r:" "$out/stack.txt" | sed -n 's/^  path: //p')"
    fi
  else worst=null wpath="stack-depth.sh $r failed: $(tail -n 1 "$out/stack.txt")"; break; fi
done
if [[ $worst == null ]]; then
  row mcu_stack_bytes null B "-" "$wpath" "$sd_cmd"
else
  row mcu_stack_bytes "$worst" B "-" "-" "$sd_cmd, ROOT = hc_app_rx, hc_app_step (newlib callees and port hooks uncounted); deepest: $wpath"
fi

# ---- firmware step on the host ----------------------------------------------------------------
host_cmd="$bin/fw-step-bench $steps"
if "$bin/fw-step-bench" "$steps" >"$out/host.txt"; then
  row host_ns_per_step_p50 "$(kv "$out/host.txt" host_ns_per_step_p50)" ns "-" "-" "$host_cmd (full step, $((steps / 2)) samples)"
  row host_ns_per_step_p99 "$(kv "$out/host.txt" host_ns_per_step_p99)" ns "-" "-" "$host_cmd"
  row host_ns_per_step_max "$(kv "$out/host.txt" host_ns_per_step_max)" ns "-" "-" "$host_cmd (includes preemption on a loaded host)"
  for p in ctrl_step arm_model compensator guard unpack pack timer_overhead; do
    row "host_ns_${p}_p50" "$(kv "$out/host.txt" "host_ns_${p}_p50")" ns "-" "-" "$host_cmd"
  done
else
  row host_ns_per_step_p50 null ns "-" "fw-step-bench failed (exit $?)" "$host_cmd"
  failures=$((failures + 1))
fi

# ---- codegen ---------------------------------------------------------------------------------
# hinfgen, as `make gen` runs it for a spec: wall time (and CPU time, user + sys, which a loaded
# machine inflates less), median of BENCH_CODEGEN_RUNS runs; the split into stages is hinfgen's
# own "stages" line (report.json "timings"): the continuous gamma iteration, the rest of the
# synthesis stage, the sampled-data gamma iterations, reduction, verification in the sampled
# loop (discretization and float32 checks included), emission, plots; medians per stage.
name=$(basename "$SPEC" .toml)
cg_cmd="$bin/hinfgen --spec $SPEC --out-root $out/codegen"
if [[ -x $bin/hinfgen && -f $SPEC ]]; then
  : >"$out/codegen-wall.txt"; : >"$out/codegen-log.txt"
  for ((i = 0; i < cg_runs; i++)); do
    if { TIMEFORMAT='%R %U %S'; time "$bin/hinfgen" --spec "$SPEC" --out-root "$out/codegen" >>"$out/codegen-log.txt" 2>&1; } 2>>"$out/codegen-wall.txt"; then :
    else failures=$((failures + 1)); break; fi
  done
  med() { sort -n | awk '{ v[NR] = $1 } END { if (NR) printf "%.3f", v[int((NR + 1) / 2)] }'; }
  wall=$(awk '{ print $1 }' "$out/codegen-wall.txt" | med)
  cpu=$(awk '{ print $2 + $3 }' "$out/codegen-wall.txt" | med)
  row codegen_wall_s "${wall:-null}" s "< 1" "$([[ -n $wall ]] && met "$wall" '<' 1 || echo 'codegen failed')" "$cg_cmd (median of $cg_runs; load average $(cut -d' ' -f1 /proc/loadavg))"
  row codegen_cpu_s "${cpu:-null}" s "-" "$([[ -n $cpu ]] && echo - || echo 'codegen failed')" "$cg_cmd (user + sys incl. gnuplot, median of $cg_runs)"
  # the design alone (what python-control's hinfsyn + reduction + c2d does): no figures; each run
  # is followed by one of the reference peer (tests/bench/peer_python_control.py, the same problem
  # solved by python-control + slycot as a whole process) when $peer_py can import them, so the
  # two medians come from the same minutes of the machine
  : >"$out/codegen-wall-np.txt"; : >"$out/peer-wall.txt"
  peer_ok=0; "$peer_py" -c 'import control, slycot' 2>/dev/null && peer_ok=1
  np_report=$out/codegen-no-plots/report.json
  peer_cmd="$peer_py tests/bench/peer_python_control.py $SPEC $np_report ORDER"
  for ((i = 0; i < cg_runs; i++)); do
    if { TIMEFORMAT='%R'; time "$bin/hinfgen" --spec "$SPEC" --out "$out/codegen-no-plots" --no-plots >/dev/null 2>&1; } 2>>"$out/codegen-wall-np.txt"; then :
    else failures=$((failures + 1)); break; fi
    ((peer_ok)) || continue
    order=$(sed -n 's/.*"emitted_order": *\([0-9]*\).*/\1/p' "$np_report" | head -n 1)
    if { TIMEFORMAT='%R'; time "$peer_py" tests/bench/peer_python_control.py "$SPEC" "$np_report" "${order:-0}" >"$out/peer-log.txt" 2>&1; } 2>>"$out/peer-wall.txt"; then :
    else peer_ok=0; failures=$((failures + 1)); : >"$out/peer-wall.txt"; fi
  done
  wnp=$(med <"$out/codegen-wall-np.txt")
  row codegen_wall_no_plots_s "${wnp:-null}" s "<= 0.3" "$([[ -n $wnp ]] && met "$wnp" '<=' 0.3 || echo 'codegen failed')" "$bin/hinfgen --spec $SPEC --out $out/codegen-no-plots --no-plots (median of $cg_runs; load average $(cut -d' ' -f1 /proc/loadavg))"
  wpeer=$(med <"$out/peer-wall.txt")
  if [[ -n $wpeer && -n $wnp ]]; then
    row peer_python_control_wall_s "$wpeer" s "-" "-" "$peer_cmd (median of $cg_runs, each after a hinfgen run; $(cat "$out/peer-log.txt"))"
    ratio=$(calc '%.3f' "$wnp / $wpeer")
    row codegen_to_peer_ratio "$ratio" "-" "<= 0.15" "$(met "$ratio" '<=' 0.15)" "codegen_wall_no_plots_s / peer_python_control_wall_s"
  elif ((peer_ok)); then
    row codegen_to_peer_ratio null "-" "<= 0.15" "not measured: hinfgen failed" "$peer_cmd"
  else
    row codegen_to_peer_ratio null "-" "<= 0.15" "not measurable: $peer_py cannot import control and slycot (pip install control slycot; BENCH_PEER_PYTHON names the interpreter)" "$peer_cmd"
  fi
  stage() { sed -n "s/^hinfgen: $name: stages .*\b$1 \([0-9.]*\).*/\1/p" "$out/codegen-log.txt" | med; }
  for st in synthesis_gamma_iteration_s synthesis_checks_report_plots_s sampled_synthesis_s reduction_s verification_s emission_s plots_s; do
    v=$(stage "$st")
    row "codegen_${st}" "${v:-null}" s "-" "$([[ -n $v ]] && echo - || echo 'hinfgen printed no stage times')" "$cg_cmd (its printed 'stages' line, median)"
  done
  # the older two figures, kept: the synthesis gamma iteration and the implementation total
  syn=$(stage synthesis_gamma_iteration_s)
  row codegen_synthesis_s "${syn:-null}" s "-" "$([[ -n $syn ]] && echo - || echo 'hinfgen printed no synthesis time')" "$cg_cmd (gamma iteration, median)"
  impl=$(sed -n 's/^hinfgen: .*, implementation \([0-9.]*\) s$/\1/p' "$out/codegen-log.txt" | med)
  row codegen_impl_s "${impl:-null}" s "-" "$([[ -n $impl ]] && echo - || echo 'hinfgen printed no implementation time')" "$cg_cmd (implementation stages: sampled synthesis + reduction + verification + emission + plots, its printed total, median)"
else
  row codegen_wall_s null s "< 1" "not measurable: $bin/hinfgen or $SPEC missing" "$cg_cmd"
fi

# ---- bus ----------------------------------------------------------------------------------------
if "$bin/canbudget" >"$out/canbudget.txt"; then bus_rc=0; else bus_rc=$?; fi
if grep -q 'Control cycle' "$out/canbudget.txt"; then
  bits=$(awk -F'|' '$3 ~ /SENSOR_1/ { gsub(/ /, "", $5); print $5 }' "$out/canbudget.txt")
  tbits=$(awk -F'|' '$3 ~ /TORQUE/ { gsub(/ /, "", $5); print $5 }' "$out/canbudget.txt")
  cyc=$(sed -n 's/^Control cycle.*: \([0-9]*\) bits = .*/\1/p' "$out/canbudget.txt")
  load=$(sed -n 's/^Control cycle.* = \([0-9.]*\) % of the bus.*/\1/p' "$out/canbudget.txt")
  total=$(sed -n 's/^Total cyclic load at [0-9]* Hz: \([0-9.]*\) %.*/\1/p' "$out/canbudget.txt")
  maxhz=$(sed -n 's/^Maximum loop rate: \([0-9]*\) Hz with the control.*/\1/p' "$out/canbudget.txt")
  max40=$(sed -n 's/.*; \([0-9]*\) Hz at the 40 % target.*/\1/p' "$out/canbudget.txt")
  row bus_bits_sensor_frame "$bits" bit "-" "-" "$bin/canbudget (DLC 8, worst-case stuffing + 3-bit IFS)"
  row bus_bits_torque_frame "$tbits" bit "-" "-" "$bin/canbudget (DLC 7)"
  row bus_bits_per_cycle "$cyc" bit "-" "-" "$bin/canbudget (2 sensor + 1 torque frame)"
  row bus_load_1khz "$load" "%" "<= 40" "$(met "$load" '<=' 40)" "$bin/canbudget (control cycle, 1 kHz, 1 Mbit/s)"
  row bus_total_load_1khz "$total" "%" "-" "-" "$bin/canbudget (with heartbeat + telemetry)"
  row bus_max_loop_hz "$maxhz" Hz "-" "-" "$bin/canbudget (control cycle alone at 100 %)"
  row bus_max_loop_hz_at_40pct "$max40" Hz "-" "-" "$bin/canbudget"
else
  row bus_load_1khz null "%" "<= 40" "canbudget failed (exit $bus_rc)" "$bin/canbudget"
  failures=$((failures + 1))
fi

# ---- ODE world -----------------------------------------------------------------------------------
ode_cmd="$bin/hostsim-ode-bench $ode_n"
if "$bin/hostsim-ode-bench" "$ode_n" >"$out/ode.txt"; then
  row ode_steps_per_s "$(kv "$out/ode.txt" ode_steps_per_s)" steps/s "-" "-" "$ode_cmd (h = 1e-4 s, mostly in contact)"
  row ode_sim_speed "$(kv "$out/ode.txt" ode_sim_speed)" sim_s/wall_s "-" "-" "$ode_cmd"
else
  row ode_steps_per_s null steps/s "-" "hostsim-ode-bench failed (exit $?)" "$ode_cmd"
  failures=$((failures + 1))
fi

# ---- HIL -----------------------------------------------------------------------------------------
# Lockstep speed in the VM: one run of the paper's scenario through tests/vm/with-vcan (QEMU,
# TCG here); simulated seconds per wall second of hostsim's loop (summary.json), VM boot excluded.
hil_cmd="tests/vm/with-vcan tests/bench/hil-lockstep.sh $out/hil"
hil_why="not measured: BENCH_HIL=0"
if [[ ${BENCH_HIL:-1} == 1 ]]; then
  rm -rf "$out/hil"
  if [[ ! -x $bin/hostsim || ! -x $(dirname "$bin")/tests/firmware/fw-linux-testdesign ]]; then
    hil_why="not measured: $bin/hostsim or $(dirname "$bin")/tests/firmware/fw-linux-testdesign missing"
  elif tests/vm/with-vcan tests/bench/hil-lockstep.sh "$out/hil" "$bin" >"$out/hil.log" 2>&1 &&
       [[ -f $out/hil/summary.json ]]; then
    hj() { tr ',{}' '\n\n\n' <"$out/hil/summary.json" | sed -n "s/^ *\"$1\": *\([0-9.eE+-]*\).*/\1/p"; }
    dur=$(hj duration_s) wall=$(hj wall_time_s) label=$(sed -n 's/.*"controller": *"\([^"]*\)".*/\1/p' "$out/hil/summary.json")
    hil_why=""
    hil_speed=$(calc '%.3f' "$dur / $wall")
    row hil_lockstep_speed_vm "$hil_speed" sim_s/wall_s "-" "-" \
      "$hil_cmd (paper_contact, $dur s simulated in $wall s; controller $label; $( [[ -e /sys/class/net/vcan0 ]] && echo native || echo 'QEMU VM, TCG'))"
  else
    hil_why="HIL run failed (see $out/hil.log)"
    failures=$((failures + 1))
  fi
fi
[[ -n $hil_why ]] && row hil_lockstep_speed_vm null sim_s/wall_s "-" "$hil_why" "$hil_cmd"
# sj FILE KEY: a number (or null) from a flat summary.json
sj() { tr ',{}' '\n\n\n' <"$1" | sed -n "s/^ *\"$2\": *\([0-9.eE+-]*\|null\).*/\1/p" | head -n 1; }
where=$( [[ -e /sys/class/net/vcan0 ]] && echo native || echo 'QEMU VM, TCG' )
# the lockstep run's round trip (hostsim: sensor frames sent -> torque frame echoing them received)
if [[ -f $out/hil/summary.json && -z $hil_why ]]; then
  for p in p50 p99 max; do
    v=$(sj "$out/hil/summary.json" "roundtrip_us_$p")
    row "hil_lockstep_roundtrip_us_${p}_vm" "${v:-null}" us "-" "$([[ -n $v && $v != null ]] && echo - || echo 'hostsim wrote no round trip')" "$hil_cmd (hostsim summary.json roundtrip_us_$p; $where)"
  done
else
  row hil_lockstep_roundtrip_us_p50_vm null us "-" "${hil_why:-no lockstep run}" "$hil_cmd"
fi

# Realtime: fw-linux --realtime against hostsim --realtime for BENCH_RT_WALL_S (>= 60) s of wall
# time (tests/bench/hil-realtime.sh). hostsim: period error |w_k - w_k-1 - Ts| of its step
# wake-ups, wake lateness, round trip of the answered steps; fw-linux: the same period error of
# its own loop and its compute time (exit summary, 1 us histogram).
rt_wall=${BENCH_RT_WALL_S:-60}
rt_cmd="tests/vm/with-vcan tests/bench/hil-realtime.sh $out/hil-rt $bin tests/bench/realtime_60s.toml $rt_wall"
rt_why=""
if [[ ${BENCH_HIL:-1} == 1 ]]; then
  rm -rf "$out/hil-rt"
  if [[ ! -x $bin/hostsim ]]; then
    rt_why="not measured: $bin/hostsim missing"
  elif tests/vm/with-vcan tests/bench/hil-realtime.sh "$out/hil-rt" "$bin" tests/bench/realtime_60s.toml "$rt_wall" >"$out/hil-rt.log" 2>&1 ||
       [[ -f $out/hil-rt/summary.json ]]; then
    rj=$out/hil-rt/summary.json
    if [[ ! -f $rj ]]; then
      rt_why="realtime HIL run failed (see $out/hil-rt.log)"; failures=$((failures + 1))
    else
      steps=$(sj "$rj" steps) misses=$(sj "$rj" deadline_misses) wall=$(sj "$rj" wall_time_s)
      simd=$(calc '%.3f' "$steps * 0.001")
      ctx="$where; $steps steps ($simd s simulated) in $wall s wall, $misses deadline misses"
      row hil_rt_wall_s_vm "$wall" s ">= 60" "$(met "$wall" '>=' 59.9)" "$rt_cmd (hostsim wall_time_s; $where)"
      row hil_rt_steps_vm "$steps" steps "-" "-" "$rt_cmd (hostsim steps; $ctx)"
      row hil_rt_deadline_misses_vm "$misses" steps "-" "-" "$rt_cmd (hostsim deadline_misses: torque not back by t_k+1)"
      for p in p50 p99 max; do
        v=$(sj "$rj" "period_err_us_$p")
        row "hil_rt_period_err_us_${p}_vm" "${v:-null}" us "$([[ $p == p99 ]] && echo '<= 50 (native)' || echo -)" \
          "$([[ $p == p99 && -n $v && $v != null ]] && met "$v" '<=' 50 | sed 's/NO/NO (VM, not the native target)/' || echo -)" \
          "$rt_cmd (hostsim period_err_us_$p: |w_k - w_k-1 - 1 ms| of its step wake-ups; $ctx)"
      done
      for p in p50 p99 max; do
        v=$(sj "$rj" "roundtrip_us_$p")
        why=-; [[ -z $v || $v == null ]] && { v=null; why="no step answered by its deadline in this run ($misses of $steps missed)"; }
        row "hil_rt_roundtrip_us_${p}_vm" "$v" us "-" "$why" "$rt_cmd (hostsim roundtrip_us_$p: sensor frames sent -> torque echoing them received, answered steps; $ctx)"
      done
      fl=$(grep '^fw-linux: timing ' "$out/hil-rt/controller.log" | tail -n 1)
      for f in period_err compute; do
        for p in p50 p99 max; do
          v=$(awk -v f="${f}_us" -v p="$p" '{ for (i = 1; i < NF; ++i) if ($i == f) for (j = i + 1; j < NF; ++j) if ($j == p) { print $(j + 1); exit } }' <<<"$fl")
          row "fw_rt_${f}_us_${p}_vm" "${v:-null}" us "-" "$([[ -n $v ]] && echo - || echo 'fw-linux printed no timing line')" \
            "$rt_cmd (fw-linux exit summary '${f}_us $p', 1 us bins; $where)"
        done
      done
    fi
  else
    rt_why="realtime HIL run failed (see $out/hil-rt.log)"; failures=$((failures + 1))
  fi
else
  rt_why="not measured: BENCH_HIL=0"
fi
[[ -n $rt_why ]] && row hil_rt_period_err_us_p99_vm null us "-" "$rt_why" "$rt_cmd"
row hil_lockstep_speed_native null sim_s/wall_s "-" "not measurable here: this kernel has no CAN (no can/vcan modules; tests/vm/with-vcan boots a VM for vcan)" "WITH_VCAN_MODE=native $hil_cmd on a host with vcan"
row hil_period_err_us_p99 null us "<= 50 (native)" "not measurable here: this kernel has no CAN, so no native vcan; the VM figures above are TCG-emulated and say nothing about a native host" "WITH_VCAN_MODE=native $rt_cmd on a host with vcan"
row hil_roundtrip_us_p99 null us "-" "not measurable here: as above" "WITH_VCAN_MODE=native $rt_cmd on a host with vcan"

# ---- the table and the JSON ---------------------------------------------------------------------
machine="$(uname -srm), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end of the run"
date_utc=$(date -u '+%Y-%m-%d %H:%M UTC')
{
  echo "hinfcontact benchmarks, $date_utc; $machine; commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "MCU figures: QEMU netduinoplus2 (STM32F405, Cortex-M4F) + insncount plugin: instruction counts, not cycles; CPU load assumes CPI $cpi at 168 MHz."
  echo "Host ns and wall-time figures: measured on a shared 2-core machine with other engineers' builds running (load average above): noisy; p50 is the robust one."
  echo
  echo "| figure | value | unit | target | met? | command |"
  echo "|---|---:|---|---|---|---|"
  awk -F'\t' '{ printf "| %s | %s | %s | %s | %s | `%s` |\n", $1, ($2 == "null" ? "n/a" : $2), $3, $4, $5, $6 }' "$rows"
} | tee "$out/table.md"
awk -F'\t' -v date="$date_utc" -v machine="$machine" -v cpi="$cpi" '
  function esc(s) { gsub(/\\/, "\\\\", s); gsub(/"/, "\\\"", s); return s }
  { k[NR] = $1; v[NR] = $2; u[NR] = $3; t[NR] = $4; m[NR] = $5; c[NR] = $6 }
  END {
    printf "{\n  \"date\": \"%s\",\n  \"machine\": \"%s\",\n  \"mcu_cpi_assumed\": %s,\n", esc(date), esc(machine), cpi
    for (i = 1; i <= NR; i++) printf "  \"%s\": %s,\n", k[i], (v[i] == "" ? "null" : v[i])
    printf "  \"figures\": [\n"
    for (i = 1; i <= NR; i++)
      printf "    {\"key\": \"%s\", \"value\": %s, \"unit\": \"%s\", \"target\": \"%s\", \"met\": \"%s\", \"command\": \"%s\"}%s\n",
        k[i], (v[i] == "" ? "null" : v[i]), esc(u[i]), esc(t[i]), esc(m[i]), esc(c[i]), (i < NR ? "," : "")
    printf "  ]\n}\n"
  }' "$rows" >"$json"
echo "results: $json"
exit $((failures > 0))
