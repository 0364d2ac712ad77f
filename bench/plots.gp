# Plots for docs/benchmarks.md, from the data octoguard_bench --data writes.
# Run in the data directory: gnuplot ../../bench/plots.gp (scripts/bench.sh does).
set terminal svg size 640,420 dynamic font "sans,11" background "white"
set grid
set key top left
set style data linespoints

set output "fig4.svg"
set title "Fig. 4: cycle time against N (octree, paper tasks 1-3, every link moving)"
set xlabel "N (split threshold)"
set ylabel "mean cycle time (us)"
set logscale y
plot "fig4.dat" using 1:2 title "octree" lw 2 pt 7
unset logscale

set output "fig5.svg"
set title "Fig. 5: primitives added near the arms (task 3, every link moving)"
set xlabel "primitives in the workspace"
set ylabel "mean cycle time (us)"
set logscale xy
set key autotitle columnhead
plot for [i=2:*] "fig5.dat" using 1:i lw 2 pt 7
unset logscale
set key noautotitle

set output "fig6.svg"
set title "Fig. 6: the grid against G (paper tasks 1-3, every link moving)"
set xlabel "G (cells per axis)"
set ylabel "mean cycle time (us)"
set logscale xy
plot "fig6.dat" using 1:2 title "grid" lw 2 pt 7, "fig6.dat" using 1:3 title "octree (N = 10)" lw 2 dt 2 pt 0
unset logscale

set output "statics.svg"
set terminal svg size 1000,420 dynamic font "sans,11" background "white"
set multiplot layout 1,2
set key autotitle columnhead
set logscale y
set xlabel "static primitives"
set ylabel "mean cycle time (us)"
set title "crowded cell, every link moving, statics spread (far from the arms)"
plot for [i=2:*] "statics_spread.dat" using 1:i lw 2 pt 7
set title "crowded cell, every link moving, statics packed (near the arms)"
plot for [i=2:*] "statics_packed.dat" using 1:i lw 2 pt 7
unset multiplot
unset logscale

set terminal svg size 640,420 dynamic font "sans,11" background "white"
set output "moving.svg"
set title "crowded cell: cycle time against moving links (1 000 spread statics)"
set xlabel "moving links"
set ylabel "mean cycle time (us)"
set logscale y
plot for [i=2:*] "moving.dat" using 1:i lw 2 pt 7
unset logscale

set terminal svg size 640,420 dynamic font "sans,11" background "white"
set output "scaling.svg"
set title "scaling: cycle time against moving links (2 to 64 arms, every joint moving)"
set xlabel "moving links"
set ylabel "mean cycle time (us)"
set logscale xy
plot for [i=2:*] "scaling.dat" using 1:i lw 2 pt 7
unset logscale
