# Written by abcd-bench; run in this folder: gnuplot charts.gnuplot
set datafile separator ','
set terminal pngcairo noenhanced size 1500,950 font ',10'
set grid
set linetype 1 lc rgb '#9400d3' lw 1.5
set linetype 2 lc rgb '#009e73' lw 1.5
set linetype 3 lc rgb '#56b4e9' lw 1.5
set linetype 4 lc rgb '#e69f00' lw 1.5
set linetype 5 lc rgb '#f0e442' lw 1.5
set linetype 6 lc rgb '#0072b2' lw 1.5
set linetype 7 lc rgb '#e51e10' lw 1.5
set linetype 8 lc rgb '#000000' lw 1.5
set linetype 9 lc rgb '#8b4513' lw 1.5
set linetype 10 lc rgb '#ff69b4' lw 1.5
set linetype 11 lc rgb '#708090' lw 1.5
set linetype 12 lc rgb '#2e8b57' lw 1.5
set linetype 13 lc rgb '#4b0082' lw 1.5
set linetype 14 lc rgb '#b8860b' lw 1.5
set linetype 15 lc rgb '#00ced1' lw 1.5
set linetype 16 lc rgb '#dc143c' lw 1.5
set linetype 17 lc rgb '#556b2f' lw 1.5
set linetype 18 lc rgb '#1e90ff' lw 1.5
array M[16]
M[1] = 'abcd default (conservative auto)'
M[2] = 'abcd conservative 32'
M[3] = 'abcd conservative 64'
M[4] = 'abcd conservative 128'
M[5] = 'abcd conservative stencil auto'
M[6] = 'abcd fast 64'
M[7] = 'abcd fast 128'
M[8] = 'abcd fast 256'
M[9] = 'abcd fast auto'
M[10] = 'abcd fast stencil 128'
M[11] = 'abcd fast 3 views 128'
M[12] = 'abcd fast skew 128'
M[13] = 'abcd fast 3 skew views 128'
M[14] = 'FCL'
M[15] = 'Bullet'
M[16] = 'CGAL exact'
array F[8]
array PT[8]
array C[8]
F[1] = 'abcd default'
PT[1] = 7
C[1] = '#e51e10'
F[2] = 'abcd conservative (fixed side)'
PT[2] = 5
C[2] = '#0072b2'
F[3] = 'abcd fast'
PT[3] = 9
C[3] = '#009e73'
F[4] = 'abcd fast (more views)'
PT[4] = 11
C[4] = '#56b4e9'
F[5] = 'abcd stencil routing (paper)'
PT[5] = 13
C[5] = '#9400d3'
F[6] = 'FCL'
PT[6] = 2
C[6] = '#e69f00'
F[7] = 'Bullet'
PT[7] = 3
C[7] = '#000000'
F[8] = 'CGAL exact'
PT[8] = 1
C[8] = '#8b4513'
set output 'pareto.png'
set multiplot layout 2,3 title 'median wall time per frame against hit ratio; ringed and named: the non-dominated methods (amd-epyc-2c-llvmpipe)'
set logscale x
set xlabel 'median ms per frame'
set ylabel 'hit ratio %'
set yrange [0:112]
set key off
set title 'a_bunnies'
plot for [i=1:|F|] 'summary.csv' using (strcol(1) eq 'a_bunnies' && strcol(3) eq F[i] ? $4 : 1/0):8 with points pt PT[i] ps 1.6 lc rgb C[i] title F[i], \
  'front.csv' using (strcol(1) eq 'a_bunnies' ? $2 : 1/0):3 with points pt 6 ps 3 lc rgb '#404040' notitle, \
  'front.csv' using (strcol(1) eq 'a_bunnies' ? $2 : 1/0):3:4 with labels left offset char 0.6,0.6 font ',7' notitle, \
  'summary.csv' using (strcol(1) eq 'a_bunnies' && $9 > 0 ? $4 : 1/0):8:(sprintf('%d FP', $9)) with labels offset char 0,-1 font ',7' tc rgb '#c00000' notitle
set title 'b_deforming'
plot for [i=1:|F|] 'summary.csv' using (strcol(1) eq 'b_deforming' && strcol(3) eq F[i] ? $4 : 1/0):8 with points pt PT[i] ps 1.6 lc rgb C[i] title F[i], \
  'front.csv' using (strcol(1) eq 'b_deforming' ? $2 : 1/0):3 with points pt 6 ps 3 lc rgb '#404040' notitle, \
  'front.csv' using (strcol(1) eq 'b_deforming' ? $2 : 1/0):3:4 with labels left offset char 0.6,0.6 font ',7' notitle, \
  'summary.csv' using (strcol(1) eq 'b_deforming' && $9 > 0 ? $4 : 1/0):8:(sprintf('%d FP', $9)) with labels offset char 0,-1 font ',7' tc rgb '#c00000' notitle
set title 'c_torn_cloth'
plot for [i=1:|F|] 'summary.csv' using (strcol(1) eq 'c_torn_cloth' && strcol(3) eq F[i] ? $4 : 1/0):8 with points pt PT[i] ps 1.6 lc rgb C[i] title F[i], \
  'front.csv' using (strcol(1) eq 'c_torn_cloth' ? $2 : 1/0):3 with points pt 6 ps 3 lc rgb '#404040' notitle, \
  'front.csv' using (strcol(1) eq 'c_torn_cloth' ? $2 : 1/0):3:4 with labels left offset char 0.6,0.6 font ',7' notitle, \
  'summary.csv' using (strcol(1) eq 'c_torn_cloth' && $9 > 0 ? $4 : 1/0):8:(sprintf('%d FP', $9)) with labels offset char 0,-1 font ',7' tc rgb '#c00000' notitle
set title 'd_cloth_self'
plot for [i=1:|F|] 'summary.csv' using (strcol(1) eq 'd_cloth_self' && strcol(3) eq F[i] ? $4 : 1/0):8 with points pt PT[i] ps 1.6 lc rgb C[i] title F[i], \
  'front.csv' using (strcol(1) eq 'd_cloth_self' ? $2 : 1/0):3 with points pt 6 ps 3 lc rgb '#404040' notitle, \
  'front.csv' using (strcol(1) eq 'd_cloth_self' ? $2 : 1/0):3:4 with labels left offset char 0.6,0.6 font ',7' notitle, \
  'summary.csv' using (strcol(1) eq 'd_cloth_self' && $9 > 0 ? $4 : 1/0):8:(sprintf('%d FP', $9)) with labels offset char 0,-1 font ',7' tc rgb '#c00000' notitle
set title 'e_deep'
plot for [i=1:|F|] 'summary.csv' using (strcol(1) eq 'e_deep' && strcol(3) eq F[i] ? $4 : 1/0):8 with points pt PT[i] ps 1.6 lc rgb C[i] title F[i], \
  'front.csv' using (strcol(1) eq 'e_deep' ? $2 : 1/0):3 with points pt 6 ps 3 lc rgb '#404040' notitle, \
  'front.csv' using (strcol(1) eq 'e_deep' ? $2 : 1/0):3:4 with labels left offset char 0.6,0.6 font ',7' notitle, \
  'summary.csv' using (strcol(1) eq 'e_deep' && $9 > 0 ? $4 : 1/0):8:(sprintf('%d FP', $9)) with labels offset char 0,-1 font ',7' tc rgb '#c00000' notitle
set key center center font ',9' maxrows 20
unset border
unset tics
unset xlabel
unset ylabel
set title ''
unset logscale
set xrange [0:1]
set yrange [0:1]
plot for [i=1:|F|] NaN with points pt PT[i] ps 1.6 lc rgb C[i] title F[i], NaN with points pt 6 ps 3 lc rgb '#404040' title 'non-dominated (time, pairs, FP), named'
set border
set tics
set xrange [*:*]
unset multiplot
unset logscale
set yrange [*:*]
set key outside right font ',8'
set output 'frames.png'
set multiplot layout 2,3 title 'time per frame (amd-epyc-2c-llvmpipe)'
set logscale y
set xlabel 'frame'
set ylabel 'ms'
set title 'a_bunnies'
unset key
plot for [i=1:|M|] 'frames.csv' using (strcol(1) eq 'a_bunnies' && strcol(3) eq M[i] ? $2 : 1/0):5 with lines lt i title M[i]
set title 'b_deforming'
unset key
plot for [i=1:|M|] 'frames.csv' using (strcol(1) eq 'b_deforming' && strcol(3) eq M[i] ? $2 : 1/0):5 with lines lt i title M[i]
set title 'c_torn_cloth'
unset key
plot for [i=1:|M|] 'frames.csv' using (strcol(1) eq 'c_torn_cloth' && strcol(3) eq M[i] ? $2 : 1/0):5 with lines lt i title M[i]
set title 'd_cloth_self'
unset key
plot for [i=1:|M|] 'frames.csv' using (strcol(1) eq 'd_cloth_self' && strcol(3) eq M[i] ? $2 : 1/0):5 with lines lt i title M[i]
set title 'e_deep'
set key outside right
plot for [i=1:|M|] 'frames.csv' using (strcol(1) eq 'e_deep' && strcol(3) eq M[i] ? $2 : 1/0):5 with lines lt i title M[i]
unset multiplot
set key outside right
set output 'scaling.png'
set title 'two overlapping spheres in rigid motion: median ms per frame after the first (amd-epyc-2c-llvmpipe)'
set logscale xy
set xlabel 'triangles per object'
set ylabel 'ms'
plot for [i=1:|M|] 'scaling-summary.csv' using (strcol(2) eq M[i] ? $1 : 1/0):3 with linespoints lt i title M[i]
set output 'stages.png'
unset logscale
unset xlabel
set title 'abcd per stage, median frame (amd-epyc-2c-llvmpipe)'
set style data histograms
set style histogram rowstacked
set style fill solid 0.8
set boxwidth 0.8
set xtics rotate by -35 font ',8'
set ylabel 'ms'
plot 'stages.csv' using 3:xtic(sprintf('%s, %s', strcol(1), strcol(2))) title 'CPU: broad phase, cells', '' using 4 title 'GPU stages (as the CPU waited for them)', '' using 5 title 'CPU: narrow phase', '' using 6 title 'World updates, rest'
