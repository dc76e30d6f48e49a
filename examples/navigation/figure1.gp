# Figure 1 of the paper: V^π of the greedy policy learned so far, for Sarsa(λ) (Concrete),
# active and passive abstraction, with V* (averaged over the tasks) for reference.
load 'style.gp'
set title sprintf("V^π of the greedy policy, mean and 95%% CI (%s)", subtitle)
set ylabel 'V^π'
set yrange [0:*]
agents = "concrete abs_active abs_passive"
title(i) = i == 1 ? 'Concrete (Sarsa(λ))' : i == 2 ? 'Abs-active' : 'Abs-passive'
plot for [i=1:3] data using 4:(low(word(agents,i),'policy_value',1)):(high(word(agents,i),'policy_value',1)) \
       with filledcurves fs transparent solid 0.2 noborder lc rgb word(colors,i) notitle, \
     for [i=1:3] data using 4:(mean(word(agents,i),'policy_value',1)) with lines lw 2 lc rgb word(colors,i) title title(i), \
     data using 4:(mean('optimal','policy_value',1)) with lines dt 2 lw 1.5 lc rgb '#000000' title 'V* (optimal)'
