# Written by abcd-bench; run in this folder: gnuplot volume.gnuplot
set datafile separator ','
set terminal pngcairo noenhanced size 1500,500 font ',10'
set grid
set format y '%g'
set output 'volume.png'
set multiplot layout 1,3 title 'intersection volume against CGAL corefinement (amd-epyc-2c-llvmpipe); points: resolutions 32, 64, 128, 256'
set logscale xy
set key bottom left font ',9'
array P[4]
P[1] = 'bunny pair'
P[2] = 'deep bunny pair'
P[3] = 'spheres'
P[4] = 'boxes'
set xlabel 'median ms (volume + gradient)'
set ylabel 'relative error of the estimate'
set title 'estimate against the exact volume'
plot for [i=1:|P|] 'volume.csv' using (strcol(1) eq P[i] ? $5 : 1/0):($11 > 1e-6 ? $11 : 1e-6) with linespoints lw 1.5 pt 7 title P[i], 0.01 with lines dt 2 lc rgb '#808080' title '1%'
set ylabel 'bracket width / exact volume'
set title 'the bracket [lower, upper]'
plot for [i=1:|P|] 'volume.csv' using (strcol(1) eq P[i] ? $5 : 1/0):12 with linespoints lw 1.5 pt 7 title P[i]
set xlabel 'triangles of the growing sphere'
set ylabel 'median ms'
set title 'a growing sphere against a fixed one'
set key top left
plot 'volume-sizes.csv' using 1:4 with linespoints lw 1.5 pt 7 title 'abcd volume + gradient', '' using 1:6 with linespoints lw 1.5 pt 5 title 'CGAL corefinement + volume'
unset multiplot
