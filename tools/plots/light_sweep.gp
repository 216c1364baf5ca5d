# Stereo features per frame against the light level, raw and enhanced
# (tools/ablation/lmsckf_light_sweep.sh -p). Variables: raw, enh (files: light %, mean, p10), out, ttl.
set terminal pngcairo size 900,520 font ",11"
set output out
set title ttl
set logscale x
set xrange [2.5:110]
set xtics (3, 6, 10, 20, 30, 50, 100)
set xlabel "light [% of normal]"
set ylabel "stereo features per frame"
set yrange [0:*]
set grid
set key bottom right
plot raw u 1:2 w lp lw 2 pt 7 lc rgb "#888888" t "raw (mean)", \
     raw u 1:3 w lp lw 1 dt 2 pt 6 lc rgb "#888888" t "raw (10th percentile)", \
     enh u 1:2 w lp lw 2 pt 7 lc rgb "#1f77b4" t "enhanced (mean)", \
     enh u 1:3 w lp lw 1 dt 2 pt 6 lc rgb "#1f77b4" t "enhanced (10th percentile)"
