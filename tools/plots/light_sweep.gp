# Stereo features per frame against the light level, raw and enhanced
# (tools/ablation/lmsckf_light_sweep.sh -p). Variables: raw, enh (files: light %, mean, p10), out, ttl;
# optional: base (a second enhanced run, e.g. another enhancer mode) and base_t (its legend title).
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
if (exists("base")) {
  plot raw u 1:2 w lp lw 2 pt 7 lc rgb "#888888" t "raw (mean)", \
       raw u 1:3 w lp lw 1 dt 2 pt 6 lc rgb "#888888" t "raw (10th percentile)", \
       base u 1:2 w lp lw 2 pt 5 lc rgb "#d62728" t base_t." (mean)", \
       base u 1:3 w lp lw 1 dt 2 pt 4 lc rgb "#d62728" t base_t." (10th percentile)", \
       enh u 1:2 w lp lw 2 pt 7 lc rgb "#1f77b4" t "enhanced (mean)", \
       enh u 1:3 w lp lw 1 dt 2 pt 6 lc rgb "#1f77b4" t "enhanced (10th percentile)"
} else {
  plot raw u 1:2 w lp lw 2 pt 7 lc rgb "#888888" t "raw (mean)", \
       raw u 1:3 w lp lw 1 dt 2 pt 6 lc rgb "#888888" t "raw (10th percentile)", \
       enh u 1:2 w lp lw 2 pt 7 lc rgb "#1f77b4" t "enhanced (mean)", \
       enh u 1:3 w lp lw 1 dt 2 pt 6 lc rgb "#1f77b4" t "enhanced (10th percentile)"
}
