# learning.gp - learning curves of one run (the paper's Figures 4 and 8).
# Variables (gnuplot -e): dat (columns: cycle successes collisions timeouts
# steps/70 steps/trial), out, term (png|svg), ttl, paper_s, paper_c (paper's
# plateau levels, or empty).
if (!exists("term")) term = 'png'
if (term eq 'svg') { set terminal svg size 1000,600 dynamic enhanced font 'DejaVu Sans,12' } \
else { set terminal pngcairo size 1000,600 enhanced font 'DejaVu Sans,11' }
set output out

set title ttl
set xlabel 'training cycle (5,000 trials each)'
set ylabel 'trials per cycle  (steps per cycle / 70)'
set y2label 'steps per trial'
set link y2 via y*70/5000.0 inverse y*5000/70.0
set y2tics
set ytics nomirror
set yrange [0:*]
set xrange [0:*]
set grid
set key outside right top vertical
if (exists("paper_s") && paper_s ne '') { \
  set arrow 1 from graph 0, first real(paper_s) to graph 1, first real(paper_s) nohead dt 3 lw 1.5 lc rgb '#1f77b4' front; \
  set label 1 sprintf("paper's plateau: about %s successes", paper_s) at graph 0.02, first real(paper_s) left offset 0,0.7 tc rgb '#1f77b4' front }
if (exists("paper_c") && paper_c ne '') { \
  set arrow 2 from graph 0, first real(paper_c) to graph 1, first real(paper_c) nohead dt 3 lw 1.5 lc rgb '#d62728' front; \
  set label 2 sprintf("paper's plateau: about %s collisions", paper_c) at graph 0.02, first real(paper_c) left offset 0,0.7 tc rgb '#d62728' front }

plot dat u 1:2 w l lw 2 lc rgb '#1f77b4' t 'successes', \
     dat u 1:3 w l lw 2 lc rgb '#d62728' t 'collisions', \
     dat u 1:4 w l lw 1.2 lc rgb '#ff7f0e' t 'timeouts', \
     dat u 1:5 w l lw 1.5 lc rgb '#2ca02c' t 'steps / 70'
