# The figure of scenarios/paper/README.md "Posture control": run from the repository root after
# the three commands there (out/flyby_paper, out/flyby_pd, out/flyby_off): gnuplot scenarios/paper/figures/flyby_posture.gp
set terminal pngcairo size 1000,420 font ",10"
set output "scenarios/paper/figures/flyby_posture.png"
set datafile separator ","
set key autotitle columnhead
set multiplot layout 1,2
set xlabel "t [s]"
set ylabel "q_1 - q_{1,0} [deg]"
set grid
plot "out/flyby_paper/projected/timeseries.csv" using 1:(180/pi*($2-0.9)) with lines lw 2 title "eq. 5 (paper)", \
     "out/flyby_pd/projected/timeseries.csv" using 1:(180/pi*($2-0.9)) with lines lw 2 title "projected PD", \
     "out/flyby_off/projected/timeseries.csv" using 1:(180/pi*($2-0.9)) with lines lw 2 dt 2 title "no posture task"
set ylabel "clearance [mm]"
set yrange [0:200]
plot "out/flyby_paper/projected/timeseries.csv" using 1:(1000*column("clearance")) with lines lw 2 title "eq. 5 (paper)", \
     "out/flyby_pd/projected/timeseries.csv" using 1:(1000*column("clearance")) with lines lw 2 title "projected PD", \
     "out/flyby_off/projected/timeseries.csv" using 1:(1000*column("clearance")) with lines lw 2 dt 2 title "no posture task", \
     150 with lines lc rgb "gray" dt 3 title "rho_0"
unset multiplot
