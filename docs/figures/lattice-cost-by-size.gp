# Remake docs/figures/lattice-cost-by-size.png from the repository root: gnuplot docs/figures/lattice-cost-by-size.gp
set datafile separator comma
set terminal pngcairo size 1000,450 noenhanced font 'sans,11'
set output 'docs/figures/lattice-cost-by-size.png'
set multiplot layout 1,2 title 'Lattice cost against size: runners rules, 6 L^2 particles, one member on one core (2-core AMD EPYC VM, 2026-12-22)'
set logscale xy
set grid
set xlabel 'L (columns)'
set ylabel 'CPU seconds per member'
set key top left
plot 'docs/figures/lattice-cost-by-size.csv' every ::1 using 1:3 with linespoints pt 7 lw 2 title 'measured', \
     0.418*(x/100)**2.72 with lines dt 2 title 'L^2.72'
unset logscale y
set logscale x
set ylabel 'cycles per move (2.6 GHz) / moves per step'
set yrange [0:*]
plot 'docs/figures/lattice-cost-by-size.csv' every ::1 using 1:7 with linespoints pt 7 lw 2 title 'cycles per move', \
     '' every ::1 using 1:6 with linespoints pt 5 lw 2 title 'moves per step'
unset multiplot
