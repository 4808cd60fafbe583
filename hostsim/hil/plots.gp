# plots.gp: PNG plots of one HIL run from timeseries.csv (gnuplot, pngcairo or png terminal).
# Called by hostsim/hil/plot.sh with: csv, outdir, tc (contact time s), title.
set datafile separator ","
set key top right
set grid
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) { set terminal pngcairo noenhanced size 1000,600 font ",10" } else { set terminal png noenhanced size 1000,600 }

# f_z is the force applied by the tool to the surface (pressing down is negative): plot -f_z.
set output outdir."/force.png"
set title title.": contact force (pressing = -f_z)"
set xlabel "t [s]"; set ylabel "force [N]"
plot csv using 1:(-$11) skip 1 with lines lw 2 title "-f_z true", \
     csv using 1:(-$13) skip 1 with lines dt 2 title "-f_z sensed", \
     csv using 1:(-$15) skip 1 with lines lw 1 lc rgb "black" title "-f_d,z", \
     csv using 1:10 skip 1 with lines title "f_x"

set output outdir."/position.png"
unset title
set multiplot layout 2,1 title title.": end-effector position"
set ylabel "x [m]"; unset xlabel
plot csv using 1:6 skip 1 with lines lw 2 title "x", csv using 1:8 skip 1 with lines lc rgb "black" title "x_d"
set ylabel "z [mm]"; set xlabel "t [s]"
plot csv using 1:($7*1000) skip 1 with lines lw 2 title "z", csv using 1:($9*1000) skip 1 with lines lc rgb "black" title "z_d"
unset multiplot

# The contact transition zoomed: 50 ms before to 250 ms after the first touch.
set output outdir."/contact_zoom.png"
unset title
set multiplot layout 2,1 title title.sprintf(": contact transition at t = %.4f s", tc)
set xrange [tc-0.05:tc+0.25]
set ylabel "force [N]"; unset xlabel
plot csv using 1:(-$11) skip 1 with lines lw 2 title "-f_z true", \
     csv using 1:(-$15) skip 1 with lines lc rgb "black" title "-f_d,z", \
     csv using 1:20 skip 1 with lines dt 3 title "|f_z| peak in step"
set ylabel "penetration [um]"; set xlabel "t [s]"
plot csv using 1:($18*1e6) skip 1 with lines lw 2 title "penetration"
unset multiplot
