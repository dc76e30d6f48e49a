# Figure 3 of the paper: discounted return per episode of Sarsa(λ), S2L-RL without and with reuse,
# each run's series smoothed over `window` episodes (centred) before the mean and CI over runs.
load 'style.gp'
set title sprintf("Discounted return, %d-episode moving average, mean and 95%% CI (%s)", window, subtitle)
set ylabel 'discounted return'
set yrange [0:*]
agents = "sarsa s2l s2l_reuse"
title(i) = i == 1 ? 'Sarsa(λ)' : i == 2 ? 'S2L-RL' : 'S2L-RL with reuse'
plot for [i=1:3] data using 4:(low(word(agents,i),'discounted_return',window)):(high(word(agents,i),'discounted_return',window)) \
       with filledcurves fs transparent solid 0.2 noborder lc rgb word(colors,i) notitle, \
     for [i=1:3] data using 4:(mean(word(agents,i),'discounted_return',window)) with lines lw 2 lc rgb word(colors,i) title title(i)
