# Figure 4 of the paper: which policy S2L-RL with reuse follows in episode k (fraction of the runs),
# each run's indicator smoothed over `window` episodes (centred) before the mean and CI over runs.
load 'style.gp'
set title sprintf("Policy followed by S2L-RL with reuse, %d-episode moving average (%s)", window, subtitle)
set ylabel 'fraction of runs'
set yrange [0:1]
kinds = "concrete abstract past"
title(i) = i == 1 ? 'concrete π_c' : i == 2 ? 'abstract π_{ab}' : 'past π_{past}'
plot for [i=1:3] data using 4:(low('s2l_reuse',word(kinds,i),window)):(high('s2l_reuse',word(kinds,i),window)) \
       with filledcurves fs transparent solid 0.2 noborder lc rgb word(colors,i) notitle, \
     for [i=1:3] data using 4:(mean('s2l_reuse',word(kinds,i),window)) with lines lw 2 lc rgb word(colors,i) title title(i)
