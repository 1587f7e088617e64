# tablesize.gp - evaluation success rate against the table's flash size (firmware study).
# Variables: files (space-separated, columns: flash_bytes success_pct collision_pct
# size_cells), name1..nameN (format of each file), out, term, ttl.
if (!exists("term")) term = 'png'
if (term eq 'svg') { set terminal svg size 1000,620 dynamic enhanced font 'DejaVu Sans,12' } \
else { set terminal pngcairo size 1000,620 enhanced font 'DejaVu Sans,11' }
set output out

n = words(files)
cols = '#1f77b4 #d62728 #2ca02c #9467bd #8c564b #e377c2'
set title ttl
set logscale x 2
set format x '%g'
set xlabel 'table size in flash (KiB = 1,024 bytes, log scale)'
set ylabel 'evaluation starts (%)'
set yrange [0:100]
set grid
set key below horizontal
plot for [i=1:n] word(files,i) u ($1/1024.0):2 w lp lw 2 pt 7 lc rgb word(cols,i) t value('name'.i).': success', \
     for [i=1:n] word(files,i) u ($1/1024.0):3 w lp lw 1.2 dt 2 pt 6 lc rgb word(cols,i) t value('name'.i).': collision', \
     for [i=1:n] word(files,i) u ($1/1024.0):2:(sprintf('%d cells', $4)) w labels offset 0,1 font ',9' tc rgb word(cols,i) notitle
