# Bias over time vs ground truth (like the paper's Fig. 4), from a
# lmsckf_gyro_bias CSV (t_s,b_x,b_y,b_z,sigma_x,sigma_y,sigma_z,gt_x,gt_y,gt_z,static,gravity).
#   gnuplot -e "in='bias.csv'; out='docs/img/bias_v101.png'; ttl='EuRoC V1\\_01'" tools/plots/bias_fig4.gp
# Optional: cmp='paper_mode.csv' adds a second estimate (dashed).
if (!exists("in")) in = 'bias.csv'
if (!exists("out")) out = 'bias.png'
if (!exists("ttl")) ttl = 'gyro bias'
set terminal pngcairo size 1100,900 font ",10"
set output out
set datafile separator ","
set datafile missing "n/a"
set key top right horizontal font ",9"
set grid
set multiplot layout 3,1 title ttl." — gyro bias estimate (red, ±1σ band) vs ground truth (black)"
axes = "x y z"
if (!exists("half")) half = 0.008   # y half-range around the mean ground truth [rad/s]
do for [i=1:3] {
  set yrange [*:*]
  stats in u i+7 every ::1 nooutput
  set yrange [STATS_mean - half : STATS_mean + half]
  set ylabel sprintf("b_%s [rad/s]", word(axes, i))
  if (i == 3) { set xlabel "t [s]" } else { unset xlabel }
  if (exists("cmp")) {
    plot in u 1:(column(i+1)-column(i+4)):(column(i+1)+column(i+4)) every ::1 w filledcurves fc rgb "#f4b6b6" notitle, \
         in u 1:(column(i+7)) every ::1 w l lw 2 lc rgb "black" t "ground truth", \
         cmp u 1:(column(i+1)) every ::1 w l lw 1 dt 2 lc rgb "#3060c0" t "paper mode (q3 := 0)", \
         in u 1:(column(i+1)) every ::1 w l lw 1.5 lc rgb "#c00000" t "error-state mode (default)"
  } else {
    plot in u 1:(column(i+1)-column(i+4)):(column(i+1)+column(i+4)) every ::1 w filledcurves fc rgb "#f4b6b6" notitle, \
         in u 1:(column(i+7)) every ::1 w l lw 2 lc rgb "black" t "ground truth", \
         in u 1:(column(i+1)) every ::1 w l lw 1.5 lc rgb "#c00000" t "estimate"
  }
}
unset multiplot
