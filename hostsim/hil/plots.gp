# plots.gp: PNG plots of one HIL run (gnuplot, pngcairo or png terminal). Called by
# hostsim/hil/plot.sh with: csv (the run's HC_TRUTH.csv from run.lcm), outdir, tc (contact time
# s), title, and the column numbers ct (t_s), cx cz (tip), cxd czd (setpoint), cfx cfz (true
# contact force), cfsz (sensed f_z), cfdz (f_d,z), cpk (|f_z| peak in the step), cpen
# (penetration).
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
