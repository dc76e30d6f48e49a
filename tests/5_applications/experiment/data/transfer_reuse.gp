# transfer_reuse: drawn by rmdp report. Redraw with
#   gnuplot -e "format='svg'" transfer_reuse.gp > transfer_reuse.svg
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
set title 'Share of the episodes following the past policy of each source task' . "\n" . 'reuse'
set xlabel 'source task'
set ylabel 'target task'
set xtics ('goal=4' 0, 'goal=12' 1)
set ytics ('goal=4' 0, 'goal=12' 1)
set xtics rotate by -30
set xrange [-0.5:2-0.5]
set yrange [2-0.5:-0.5]
set cbrange [0:*]
set cblabel 'share of the target''s episodes'
set palette defined (0 '#ffffff', 1 '#0072B2')
unset grid
set key outside bottom center horizontal noautotitle
$matrix << EOD
0 0 0
1 0 0.5
0 1 0.25
1 1 0
EOD
$labels << EOD
0 0 "no source"
1 0 "0.50"
0 1 "0.25"
1 1 "no source"
EOD
$nosource << EOD
0 0
1 1
EOD
plot $matrix using 1:2:3 with image notitle, \
     $nosource using 1:2:(0.5):(0.5) with boxxy fs solid 1.0 noborder lc rgb '#bbbbbb' title 'no source: no past policy of this task for this target', \
     $labels using 1:2:3 with labels notitle
