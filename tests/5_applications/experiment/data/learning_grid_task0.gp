# learning_grid_task0: drawn by rmdp report. Redraw with
#   gnuplot -e "format='svg'" learning_grid_task0.gp > learning_grid_task0.svg
# (or format='png', format='pdf')
if (!exists("format")) format = 'svg'
if (format eq 'svg') {
  set terminal svg size 800,480 dynamic noenhanced font 'Helvetica,12' background '#ffffff'
} else {
  if (format eq 'pdf') {
    set terminal pdfcairo size 7in,4.20in noenhanced font 'Helvetica,8' background '#ffffff'
  } else {
    set terminal pngcairo size 1600,960 noenhanced font 'Helvetica,20' linewidth 2 background '#ffffff'
  }
}
if (exists("output")) set output output
set grid lc rgb '#dddddd'
set border lc rgb '#444444'
set title 'Discounted return per episode, 3-episode moving average, mean and 95% CI' . "\n" . 'grid, task 0'
set xlabel 'episode'
set ylabel 'discounted return'
set key outside right top box opaque
$line1 << EOD
1 3 -16.05930710426204 22.05930710426204
2 3 -9.706204736174694 15.706204736174694
3 3 3 3
4 2.5 -10.206204736174694 15.206204736174694
EOD
$line2 << EOD
1 1 1 1
2 1 1 1
3 1 1 1
4 1 1 1
EOD
$line3 << EOD
1 2 2 2
2 2 2 2
3 2 2 2
4 2 2 2
EOD
$line4 << EOD
1 1 1 1
2 1 1 1
3 1 1 1
4 1 1 1
EOD
plot $line1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#0072B2' notitle, \
     $line1 using 1:2 with lines lw 2 dt 1 lc rgb '#0072B2' title 'sarsa', \
     $line2 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#D55E00' notitle, \
     $line2 using 1:2 with lines lw 2 dt 1 lc rgb '#D55E00' title 'eps epsilon=0.1', \
     $line3 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#009E73' notitle, \
     $line3 using 1:2 with lines lw 2 dt 1 lc rgb '#009E73' title 'eps epsilon=0.2', \
     $line4 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#CC79A7' notitle, \
     $line4 using 1:2 with lines lw 2 dt 1 lc rgb '#CC79A7' title 'reuse'
