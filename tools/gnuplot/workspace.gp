# workspace.gp - a traced motion in the workspace, the arm drawn at every step
# (the paper's Figures 12 and 17).
# Variables: scene (a gnuplot include drawing obstacles, joint-limit wedge and D),
# arm (blocks of shoulder, elbow, tip, with the step in column 3), tip (tip path),
# ends (index 0: first arm, index 1: last arm), nsteps, event, start (text), out,
# term, ttl.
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
set cbrange [0:(nsteps > 0 ? nsteps : 1)]
set cblabel 'step'
set palette defined (0 '#9ecae1', 0.5 '#3182bd', 1 '#08306b')
set key below vertical maxrows 3
ecol = (event eq 'success') ? '#2ca02c' : (event eq 'collision') ? '#d62728' : '#ff7f0e'
set object 30 circle at 0,0 size 0.012 fc rgb '#000000' fs solid front

plot arm u 1:2:3 w l lw 1 lc palette t 'arm at every step (colour: step)', \
     tip u 1:2 w lp lw 1 pt 7 ps 0.4 lc rgb '#555555' t 'tip path', \
     ends index 0 u 1:2 w lp lw 3.5 pt 7 ps 1 lc rgb '#000000' t 'start: '.start, \
     ends index 1 u 1:2 w lp lw 3.5 pt 7 ps 1 lc rgb ecol t 'end: '.event.' (step '.nsteps.')'
