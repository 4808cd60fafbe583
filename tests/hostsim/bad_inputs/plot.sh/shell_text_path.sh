# plot.sh: a run folder whose name is shell and gnuplot text (quotes, gnuplot's `!` shell escape,
# command substitution): the plots are drawn, nothing is run (paths reach gnuplot as ARGn data)
want_exit=0
want_file='r/x'"'"';!touch PWNED;'"'"'$(touch PWNED)"; !touch PWNED/force.png'
d=$w/r/x\'\;\!touch\ PWNED\;\'\$\(touch\ PWNED\)\"\;\ \!touch\ PWNED
mkdir -p "$d"
printf 't_s,x_m,z_m,xd_m,zd_m,fx_n,fz_n,fs_z_n,fd_z_n,fz_peak_n,penetration_m\n' > "$d/timeseries.csv"
for k in 0 1 2 3 4 5; do printf '0.%d,2,0,2,0,0,-%d,-%d,-10,%d,0\n' $k $k $k $k; done >> "$d/timeseries.csv"
printf '{\n  "scenario": "s",\n  "design": "d",\n  "contact_time_s": 0.2\n}\n' > "$d/summary.json"
cd "$w"
run "$OLDPWD/hostsim/hil/plot.sh" "$d"
