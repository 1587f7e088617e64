# cspace.gp - the configuration space: blocked, trapped and reachable regions,
# with the evaluation's start states by outcome (not in the paper).
# Variables: dat (grid blocks: theta1 theta2 r g b), succ, coll, tout (theta1
# theta2 start of each outcome), nsucc, ncoll, ntout (legend texts), ik (theta1
# theta2 "label"), motions (theta1 theta2 name), out, term, ttl, sub.
if (!exists("term")) term = 'png'
if (term eq 'svg') { set terminal svg size 1000,900 dynamic enhanced font 'DejaVu Sans,12' } \
else { set terminal pngcairo size 1000,900 enhanced font 'DejaVu Sans,11' }
set output out

set title ttl."\n{/*0.85 ".sub."}"
set xrange [pi/4:7*pi/4]
set yrange [-3*pi/4:3*pi/4]
set xlabel 'θ_1 (rad)'
set ylabel 'θ_2 (rad)'
set size ratio -1
set tics out
set key below vertical maxrows 3
set style fill solid 1.0 border lc rgb '#000000'

plot dat u 1:2:3:4:5 w rgbimage notitle, \
     keyentry w boxes fc rgb '#969696' t 'blocked (obstacle)', \
     keyentry w boxes fc rgb '#f5b7b1' t 'trapped (free, not connected to D)', \
     keyentry w boxes fc rgb '#ffffff' t 'reachable (connected to D)', \
     succ u 1:2 w p pt 7 ps 0.55 lc rgb '#2ca02c' t nsucc, \
     coll u 1:2 w p pt 2 ps 0.9 lw 1.6 lc rgb '#d62728' t ncoll, \
     tout u 1:2 w p pt 9 ps 0.9 lc rgb '#ff7f0e' t ntout, \
     ik u 1:2 w p pt 3 ps 2.2 lw 2 lc rgb '#000000' t 'IK solutions of D', \
     ik u 1:2:3 w labels offset 0,1.3 font ',11' notitle, \
     motions u 1:2 w p pt 6 ps 2.6 lw 2 lc rgb '#1f3fbf' t 'traced starts', \
     motions u 1:2:3 w labels offset 0,-1.5 tc rgb '#1f3fbf' notitle
