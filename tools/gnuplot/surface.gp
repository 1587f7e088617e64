# surface.gp - one or two functions over (theta1, theta2) as heat maps with
# contours (the paper's Figures 5-7 and 9-11), collision configurations greyed.
# Variables: dat (grid blocks: theta1 theta2 V mu1 mu2 sigma1 sigma2 blocked),
# cols ("3" or "4 5": the columns to draw), name1, name2 (panel titles), ik
# (theta1 theta2 "label" of the IK solutions), pal (seq|div), cb ("lo:hi"),
# clev ("start,step,end" of the contour levels), cstep (the step, as text), unit (colour-bar label), out,
# term, ttl.
if (!exists("term")) term = 'png'
ncol = words(cols)
W = (ncol == 1) ? 1000 : 1700
if (term eq 'svg') { set terminal svg size W,720 dynamic enhanced font 'DejaVu Sans,12' } \
else { set terminal pngcairo size W,720 enhanced font 'DejaVu Sans,11' }
set output out

# the contour lines of each column, into a table beside the data
set contour base
unset surface
set cntrparam levels incremental @clev
do for [i=1:ncol] {
  set table dat.'.contour'.i
  splot dat u 1:2:(column(int(word(cols,i)))) w l notitle
  unset table
}
# the outline of the collision configurations
set cntrparam levels discrete 0.5
set table dat.'.contour.blocked'
splot dat u 1:2:8 w l notitle
unset table
unset contour
set surface

if (pal eq 'div') { set palette defined (0 '#2166ac', 0.25 '#67a9cf', 0.5 '#f7f7f7', 0.75 '#ef8a62', 1 '#b2182b') } \
else { set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21908d', 0.75 '#5dc963', 1 '#fde725') }
set cbrange [@cb]
set xrange [pi/4:7*pi/4]
set yrange [-3*pi/4:3*pi/4]
set xlabel 'θ_1 (rad)'
set ylabel 'θ_2 (rad)'
set cblabel unit
set size ratio -1
set tics out
set key below horizontal

set multiplot layout 1,ncol title ttl
do for [i=1:ncol] {
  c = int(word(cols,i))
  set title value('name'.i)
  plot dat u 1:2:(column(c)) w image notitle, \
       dat u 1:2:(200):(200):(200):(column(8) > 0 ? 150 : 0) w rgbalpha notitle, \
       dat.'.contour'.i u 1:2 w l lw 0.7 lc rgb '#202020' t 'contours every '.cstep.' '.unit, \
       dat.'.contour.blocked' u 1:2 w l lw 1.5 lc rgb '#ffffff' notitle, \
       keyentry w boxes lc rgb '#c8c8c8' fs solid 0.6 border lc rgb '#ffffff' t 'collision configurations (washed out, white outline)', \
       ik u 1:2 w p pt 7 ps 2.2 lc rgb '#ffffff' notitle, \
       ik u 1:2 w p pt 6 ps 2.2 lw 2 lc rgb '#000000' t 'IK solutions of D', \
       ik u 1:2:3 w labels offset 0,1.4 font ',12' tc rgb '#000000' notitle
}
unset multiplot
