# Figure 3, second panel: the running sum of the discounted returns (reward accumulated so far).
load 'style.gp'
set title sprintf("Accumulated discounted return, mean and 95%% CI (%s)", subtitle)
set ylabel 'sum of discounted returns so far'
agents = "sarsa s2l s2l_reuse"
title(i) = i == 1 ? 'Sarsa(λ)' : i == 2 ? 'S2L-RL' : 'S2L-RL with reuse'
plot for [i=1:3] data using 4:(low(word(agents,i),'cumulative_discounted_return',1)):(high(word(agents,i),'cumulative_discounted_return',1)) \
       with filledcurves fs transparent solid 0.2 noborder lc rgb word(colors,i) notitle, \
     for [i=1:3] data using 4:(mean(word(agents,i),'cumulative_discounted_return',1)) with lines lw 2 lc rgb word(colors,i) title title(i)
