# compare.gp - learning curves of several cases on the same axes.
# Variables: files (space-separated data files, columns: cycle succ_mean succ_min
# succ_max coll_mean coll_min coll_max steps70_mean), name1..nameN (legend of
# each file), out, term, ttl, sub (second title line).
if (!exists("term")) term = 'png'
if (term eq 'svg') { set terminal svg size 1100,700 dynamic enhanced font 'DejaVu Sans,12' } \
else { set terminal pngcairo size 1100,700 enhanced font 'DejaVu Sans,11' }
set output out

n = words(files)
cols = '#1f77b4 #d62728 #2ca02c #9467bd #8c564b #e377c2'
set title ttl."\n{/*0.85 ".sub."}"
set xlabel 'training cycle (5,000 trials each)'
set ylabel 'trials per cycle  (steps per cycle / 70)'
set yrange [0:*]
set xrange [0:*]
set grid
set key below vertical maxrows n
set style fill transparent solid 0.18 noborder

plot for [i=1:n] word(files,i) u 1:3:4 w filledcurves lc rgb word(cols,i) notitle, \
     for [i=1:n] word(files,i) u 1:6:7 w filledcurves lc rgb word(cols,i) notitle, \
     for [i=1:n] word(files,i) u 1:2 w l lw 2 lc rgb word(cols,i) t value('name'.i).': successes', \
     for [i=1:n] word(files,i) u 1:5 w l lw 2 dt 2 lc rgb word(cols,i) t value('name'.i).': collisions', \
     for [i=1:n] word(files,i) u 1:8 w l lw 1.2 dt 3 lc rgb word(cols,i) t value('name'.i).': steps / 70'
