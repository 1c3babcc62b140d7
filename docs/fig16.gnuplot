# docs/fig16.png from the CSV of docs/fig16.sh (gnuplot -e "csv='...'").
set terminal pngcairo size 1100,460 font ",10"
set output 'docs/fig16.png'
set datafile separator ','
set key autotitle columnhead
set key top right
set logscale x 2
set xrange [24:1400]
set grid
set multiplot layout 1,2 title "abcd on a deep interpenetration (bunny x Wuson, 520 colliding pairs), llvmpipe"
set xlabel 'A-buffer side (pixels)'
set ylabel 'miss ratio (missed / colliding pairs)'
set yrange [-0.02:1]
plot csv every ::1::6 using 2:3 with linespoints lw 2 pt 7 lc 1 title 'fast, 1 view', \
     csv every ::8::13 using 2:3 with linespoints lw 2 pt 5 lc 2 title 'fast, 3 views', \
     csv every ::15::20 using 2:3 with linespoints lw 2 pt 9 lc 3 title 'conservative', \
     csv every ::0::0 using 2:3 with points pt 6 ps 2 lc 1 title 'fast, 1 view, side chosen per ROI', \
     csv every ::7::7 using 2:3 with points pt 4 ps 2 lc 2 title 'fast, 3 views, side chosen per ROI', \
     csv every ::14::14 using 2:3 with points pt 8 ps 2 lc 3 title 'conservative, side chosen per ROI'
set ylabel 'time per query (ms, median of 5)'
set logscale y
set yrange [*:*]
plot csv every ::1::6 using 2:5 with linespoints lw 2 pt 7 lc 1 title 'fast, 1 view', \
     csv every ::8::13 using 2:5 with linespoints lw 2 pt 5 lc 2 title 'fast, 3 views', \
     csv every ::15::20 using 2:5 with linespoints lw 2 pt 9 lc 3 title 'conservative', \
     csv every ::0::0 using 2:5 with points pt 6 ps 2 lc 1 notitle, \
     csv every ::7::7 using 2:5 with points pt 4 ps 2 lc 2 notitle, \
     csv every ::14::14 using 2:5 with points pt 8 ps 2 lc 3 notitle
unset multiplot
