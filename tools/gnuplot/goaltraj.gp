# goaltraj.gp - one goal table, one start, several destinations: the tip paths of
# greedy runs (eval --dest), the arm at the start (not in the paper).
# Variables: tips (tip_x tip_y step, one index per destination), arm (shoulder,
# elbow, tip at the start), n (destinations), scene (obstacles, wedge and the
# destinations labelled with their outcomes), out, term, ttl.
if (!exists("term")) term = 'png'
if (term eq 'svg') { set terminal svg size 960,900 dynamic enhanced font 'DejaVu Sans,12' } \
else { set terminal pngcairo size 960,900 enhanced font 'DejaVu Sans,11' }
set output out

load scene
set title ttl
set size ratio -1
set xrange [-0.52:0.52]
set yrange [-0.52:0.52]
set xlabel 'x (m)'
set ylabel 'y (m)'
set grid lc rgb '#e0e0e0'
set key below vertical maxrows 3
set object 30 circle at 0,0 size 0.012 fc rgb '#000000' fs solid front
set style line 1 lc rgb '#1f77b4' lw 2
set style line 2 lc rgb '#d62728' lw 2
set style line 3 lc rgb '#2ca02c' lw 2
set style line 4 lc rgb '#9467bd' lw 2
set style line 5 lc rgb '#ff7f0e' lw 2

plot arm u 1:2 w lp lw 3.5 pt 7 ps 1 lc rgb '#000000' t 'the arm at the start', \
     for [k=0:int(n)-1] tips index k u 1:2 w lp ls (k % 5) + 1 pt 7 ps 0.4 t sprintf('tip path to D%d', k + 1)
