# trace.gp - a traced motion against step: joint positions, velocities, torques
# and V (the paper's Figures 13-16 and 18-21).
# Variables: dat (step theta1 theta2 theta1dot theta2dot tau1 tau2 V), tau (step
# tau1 tau2, the torque applied over the step that follows), nsteps, dt (control
# interval, s, as text), out, term, ttl.
if (!exists("term")) term = 'png'
if (term eq 'svg') { set terminal svg size 1300,900 dynamic enhanced font 'DejaVu Sans,12' } \
else { set terminal pngcairo size 1300,900 enhanced font 'DejaVu Sans,11' }
set output out

set grid
if (!exists('dt')) dt = '0.02'
set xlabel 'step ('.dt.' s each)'
set xrange [0:(nsteps > 0 ? nsteps : 1)]
set key top left opaque
set offsets 0, 0, graph 0.18, graph 0.04
c1 = '#1f77b4'; c2 = '#d62728'
set multiplot layout 2,2 title ttl

set title 'Joint positions'
set ylabel 'angle (rad)'
plot dat u 1:2 w lp lw 2 pt 7 ps 0.5 lc rgb c1 t 'θ_1', \
     dat u 1:3 w lp lw 2 pt 7 ps 0.5 lc rgb c2 t 'θ_2'

set title 'Joint velocities'
set ylabel 'angular velocity (rad/s)'
plot dat u 1:4 w lp lw 2 pt 7 ps 0.5 lc rgb c1 t 'dθ_1/dt', \
     dat u 1:5 w lp lw 2 pt 7 ps 0.5 lc rgb c2 t 'dθ_2/dt', \
     0 w l lc rgb '#808080' notitle

set title 'Joint torques (held over the step that follows)'
set ylabel 'torque (Nm)'
plot tau u 1:2 w steps lw 2 lc rgb c1 t 'τ_1', \
     tau u 1:3 w steps lw 2 lc rgb c2 t 'τ_2', \
     0 w l lc rgb '#808080' notitle

set title 'Expected return'
set ylabel 'V(x)'
plot dat u 1:8 w lp lw 2 pt 7 ps 0.5 lc rgb '#2ca02c' t 'V at the step''s state'
unset multiplot
