# goalmap.gp - the goal controller's greedy success over the destination grid: one
# square per destination, coloured by its success rate over its reachable starts
# (not in the paper: Section 9.2's controller of any destination).
# Variables: dat (dest_x dest_y success starts), half (half a grid step, m), scene
# (a gnuplot include drawing the obstacles and the joint-limit wedge), out, term, ttl.
if (!exists("term")) term = 'png'
if (term eq 'svg') { set terminal svg size 960,900 dynamic enhanced font 'DejaVu Sans,12' } \
else { set terminal pngcairo size 960,900 enhanced font 'DejaVu Sans,11' }
set output out

load scene
set title ttl
set size ratio -1
set xrange [-0.52:0.52]
set yrange [-0.52:0.52]
set xlabel 'destination x (m)'
set ylabel 'destination y (m)'
set grid lc rgb '#e0e0e0'
set cbrange [0:1]
set cblabel 'greedy success (reachable starts of the destination)'
set palette defined (0 '#b2182b', 0.5 '#f4a582', 0.8 '#fddbc7', 0.9 '#d1e5f0', 1 '#2166ac')
set object 30 circle at 0,0 size 0.012 fc rgb '#000000' fs solid front
h = real(half)

plot dat u 1:2:(h):(h):3 w boxxyerror fs solid 1.0 noborder fc palette notitle
