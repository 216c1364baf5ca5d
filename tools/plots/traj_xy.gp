# Top view (x-y) and position error over time of up to two estimated
# trajectories against ground truth. Inputs are lmsckf_eval --aligned-out
# files ("t x y z"; P<name>_gt.txt and P<name>_est_aligned.txt have one row
# per associated pose, in the same order).
# usage:
#   gnuplot -e "gt1='A_gt.txt'; est1='A_est_aligned.txt'; name1='plain MSCKF'; \
#               gt2='B_gt.txt'; est2='B_est_aligned.txt'; name2='L-MSCKF'; \
#               out='docs/img/eval_traj_X.png'; ttl='V1_02 difficult'" tools/plots/traj_xy.gp
# gt2/est2/name2 are optional.
if (!exists("ttl")) ttl = "trajectory"
if (!exists("out")) out = "traj.png"
if (!exists("name1")) name1 = "estimate"
two = exists("est2")
stats gt1 u 1 nooutput
t0 = STATS_min
set terminal pngcairo size 1400,600 font "DejaVu Sans,11"
set output out
set multiplot layout 1,2 title ttl
set size ratio -1
set grid
set xlabel "x [m]"
set ylabel "y [m]"
set key outside bottom center horizontal
if (two) {
  plot gt1 u 2:3 w l lw 2 lc rgb "black" t "ground truth", \
       est1 u 2:3 w l lw 1.5 lc rgb "#d62728" t name1, \
       est2 u 2:3 w l lw 1.5 lc rgb "#1f77b4" t name2
} else {
  plot gt1 u 2:3 w l lw 2 lc rgb "black" t "ground truth", \
       est1 u 2:3 w l lw 1.5 lc rgb "#1f77b4" t name1
}
set size noratio
set xlabel "t [s]"
set ylabel "position error after alignment [m]"
err(a, b) = "< paste ".a." ".b." | grep -v '^#'"
if (two) {
  plot err(gt1, est1) u ($1-t0):(sqrt(($6-$2)**2+($7-$3)**2+($8-$4)**2)) w l lc rgb "#d62728" t name1, \
       err(gt2, est2) u ($1-t0):(sqrt(($6-$2)**2+($7-$3)**2+($8-$4)**2)) w l lc rgb "#1f77b4" t name2
} else {
  plot err(gt1, est1) u ($1-t0):(sqrt(($6-$2)**2+($7-$3)**2+($8-$4)**2)) w l lc rgb "#1f77b4" t name1
}
unset multiplot
