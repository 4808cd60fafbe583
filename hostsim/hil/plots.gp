# plots.gp: PNG plots of one HIL run (gnuplot, pngcairo or png terminal). Called by
# hostsim/hil/plot.sh as `gnuplot -c plots.gp CSV OUTDIR TC TITLE COLUMNS`: CSV the run's
# HC_TRUTH.csv from run.lcm, OUTDIR, TC the contact time [s], TITLE, and COLUMNS the column
# numbers, in this order: ct (t_s), cx cz (tip), cxd czd (setpoint), cfx cfz (true contact
# force), cfsz (sensed f_z), cfdz (f_d,z), cpk (|f_z| peak in the step), cpen (penetration).
# Paths and the title arrive as ARGn strings, i.e. as data, never as script text (no `!`, no
# macro); plot.sh makes both paths absolute, so neither starts with gnuplot's pipe characters
# ('<' for plot, '|' for set output).
csv = ARG1
outdir = ARG2
tc = real(ARG3)
title = ARG4
ct = int(word(ARG5, 1)); cx = int(word(ARG5, 2)); cz = int(word(ARG5, 3))
cxd = int(word(ARG5, 4)); czd = int(word(ARG5, 5)); cfx = int(word(ARG5, 6)); cfz = int(word(ARG5, 7))
cfsz = int(word(ARG5, 8)); cfdz = int(word(ARG5, 9)); cpk = int(word(ARG5, 10)); cpen = int(word(ARG5, 11))
set datafile separator ","
set key top right
set grid
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) { set terminal pngcairo noenhanced size 1000,600 font ",10" } else { set terminal png noenhanced size 1000,600 }

# f_z is the force applied by the tool to the surface (pressing down is negative): plot -f_z.
set output outdir."/force.png"
set title title.": contact force (pressing = -f_z)"
set xlabel "t [s]"; set ylabel "force [N]"
plot csv using ct:(-column(cfz)) skip 1 with lines lw 2 title "-f_z true", \
     csv using ct:(-column(cfsz)) skip 1 with lines dt 2 title "-f_z sensed", \
     csv using ct:(-column(cfdz)) skip 1 with lines lw 1 lc rgb "black" title "-f_d,z", \
     csv using ct:cfx skip 1 with lines title "f_x"

set output outdir."/position.png"
unset title
set multiplot layout 2,1 title title.": end-effector position"
set ylabel "x [m]"; unset xlabel
plot csv using ct:cx skip 1 with lines lw 2 title "x", csv using ct:cxd skip 1 with lines lc rgb "black" title "x_d"
set ylabel "z [mm]"; set xlabel "t [s]"
plot csv using ct:(column(cz)*1000) skip 1 with lines lw 2 title "z", csv using ct:(column(czd)*1000) skip 1 with lines lc rgb "black" title "z_d"
unset multiplot

# The contact transition zoomed: 50 ms before to 250 ms after the first touch.
set output outdir."/contact_zoom.png"
unset title
set multiplot layout 2,1 title title.sprintf(": contact transition at t = %.4f s", tc)
set xrange [tc-0.05:tc+0.25]
set ylabel "force [N]"; unset xlabel
plot csv using ct:(-column(cfz)) skip 1 with lines lw 2 title "-f_z true", \
     csv using ct:(-column(cfdz)) skip 1 with lines lc rgb "black" title "-f_d,z", \
     csv using ct:cpk skip 1 with lines dt 3 title "|f_z| peak in step"
set ylabel "penetration [um]"; set xlabel "t [s]"
plot csv using ct:(column(cpen)*1e6) skip 1 with lines lw 2 title "penetration"
unset multiplot
