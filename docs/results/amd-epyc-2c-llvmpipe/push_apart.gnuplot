# The response example's volume curve (docs/volume.md, "Pushing objects
# apart"); run in this folder: gnuplot push_apart.gnuplot
set datafile separator ','
set terminal pngcairo noenhanced size 900,500 font ',10'
set output 'push_apart.png'
set grid
set title 'abcd-push-apart: the bundled bunny pushed out of a copy, rigidly (amd-epyc-2c-llvmpipe)'
set xlabel 'frame'
set ylabel 'volume of A ∩ B'
set key top right
plot 'push_apart.csv' using 1:3:4 with filledcurves lc rgb '#c0d0f0' title 'bracket [lower, upper]', \
     '' using 1:2 with linespoints pt 7 ps 0.6 lc rgb '#0072b2' title 'estimate'
