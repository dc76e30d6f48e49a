# Shared set-up of the figure*.gp scripts, loaded by each. The program passes, with gnuplot -e:
#   data     the tidy CSV (agent,quantity,window,episode,n,mean,ci95)
#   output   the file to write; without it the picture goes to standard output (the program
#            writes that to the figure's file atomically)
#   format   'svg', 'png' or 'pdf'
#   window   the smoothing window of the smoothed curves
#   subtitle e.g. "5 tasks × 30 runs, seed 1"
# SVG for the screen; PNG at twice that size (fonts and lines scaled alike) for slides; PDF as
# vector graphics for print, 7 inches wide: the text width of a two-column paper (figure*).
if (format eq 'svg') {
  set terminal svg size 760,440 dynamic enhanced font 'Helvetica,13' background '#ffffff'
} else {
  if (format eq 'pdf') {
    set terminal pdfcairo size 7in,4.05in enhanced font 'Helvetica,9' linewidth 1 background '#ffffff'
  } else {
    set terminal pngcairo size 1520,880 enhanced font 'Helvetica,20' linewidth 2 background '#ffffff'
  }
}
if (exists('output')) { set output output }
set datafile separator ','
set grid lc rgb '#dddddd'
set border lc rgb '#444444'
# The key goes right of the plot, never over the curves.
set key outside right top vertical box opaque
set xlabel 'episode'
# Okabe-Ito colours, distinguishable with colour-blindness.
colors = "#0072B2 #D55E00 #009E73 #CC79A7 #E69F00"
# The column `col` of the rows of agent a, quantity q, window w; NaN (no point) on other rows.
# Each (agent, quantity, window) block is contiguous in the file, so no line crosses blocks.
sel(a, q, w, col) = (strcol(1) eq a && strcol(2) eq q && column(3) == w) ? column(col) : NaN
mean(a, q, w) = sel(a, q, w, 6)
low(a, q, w) = sel(a, q, w, 6) - column(7)
high(a, q, w) = sel(a, q, w, 6) + column(7)
