#!/usr/bin/env bash
# Soak and overload (issue 17 point 6; docs/reliability.md "Soak and overload").
# The whole one-host graph (launch_cfg/one_host.yaml) on a synthetic clip that
# ends where it starts, at rest (the built-in stopgo trajectory cut after whole
# waypoint cycles), looped by the replay so time keeps increasing:
#   1. soak: real time for --minutes (default 10): 0 dropped, 0 lost, the RSS
#      slope of every process (least squares after the first minute), latency
#      percentiles per minute;
#   2. overload: --rate 2x and 4x for --overload-s each, and a 1x run with a 2 s
#      burst at 4x (--inject burst): whatever is dropped must be counted
#      (0 lost), latency percentiles per 5 s window show the recovery.
# Each run is tools/bench_graph.sh (its table, samples and log in WORK/<run>/);
# the summary is WORK/summary.txt and, with gnuplot, WORK/soak.png.
#
#   tools/soak.sh [--minutes M] [--overload-s S] [--build DIR] [--work DIR] [--skip-soak] [--skip-overload]
# Exit status: 0 when every run passed its checks, 1 otherwise, 2 on a usage error.
set -euo pipefail
cd "$(dirname "$0")/.."

minutes=10
overload_s=90
build=build
work=""
do_soak=1
do_overload=1
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes=$2; shift 2 ;;
    --overload-s) overload_s=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --skip-soak) do_soak=0; shift ;;
    --skip-overload) do_overload=0; shift ;;
    -h | --help) sed -n '/^#   tools\/soak.sh/p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2 ;;
    *) echo "soak: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
work=${work:-$build/soak}
mkdir -p "$work"
work=$(cd "$work" && pwd)
bin=$build/bin
[ -x "$bin/lmsckf_synth" ] || { echo "soak: $bin/lmsckf_synth not built (cmake --build $build -j2)" >&2; exit 2; }

# stopgo: still 0-2 s at the first waypoint, then four 4 s hops (2.5 s moving, 1.5 s still) back to it, so at
# 2 + 16 k + 2.5 s it is at rest where it started. 18 s = one cycle: the seam joins 1.5 s of rest to 2 s of rest
# at the same pose (the replay shifts each loop by the clip span + 50 ms).
clip_s=18
clip=$work/clip_stopgo_${clip_s}s
if [ ! -f "$clip/mav0/light_profile.csv" ]; then
  echo "== making the loopable clip (stopgo, difficult light, ${clip_s} s): $clip"
  "$bin/lmsckf_synth" --builtin stopgo --difficulty difficult --duration "$clip_s" --seed 7 --out "$clip" --force \
    > "$work/synth.log" 2>&1 || { cat "$work/synth.log"; exit 2; }
fi
loop_s=$(awk -v d="$clip_s" 'BEGIN { print d + 0.05 }')
loops_for() { awk -v s="$1" -v l="$loop_s" 'BEGIN { n = int(s / l + 0.999); print n < 1 ? 1 : n }'; }

status=0
runs=()
run() {  # run NAME [bench_graph options]
  local name=$1
  shift
  echo
  echo "######## $name: $*"
  if tools/bench_graph.sh --build "$build" --dataset "$clip" --work "$work/$name" "$@"; then
    runs+=("$name PASS")
  else
    runs+=("$name FAIL")
    status=1
  fi
}

if [ "$do_soak" = 1 ]; then
  run soak_1x --loop "$(loops_for $((minutes * 60)))" --stats-every 60 --warmup 60 --interval 10
fi
if [ "$do_overload" = 1 ]; then
  run overload_2x --rate 2x --loop "$(loops_for $((overload_s * 2)))" --stats-every 5 --stages --shed-ok
  run overload_4x --rate 4x --loop "$(loops_for $((overload_s * 4)))" --stats-every 5 --stages --shed-ok
  # The burst 30 s into the stream (second loop), 2 s at 4x (8 s of data), then 1x again.
  run burst_4x --loop "$(loops_for "$overload_s")" --inject burst=30:2:4 --stats-every 5 --stages --shed-ok
fi

summary=$work/summary.txt
{
  echo "== lmsckf soak and overload, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "   clip $clip (stopgo, looped); each run: $work/<run>/table.txt"
  for r in "${runs[@]}"; do
    name=${r% *}
    echo
    echo "---- $r"
    grep -E '^(replay:|RESULT|latency image)' "$work/$name/table.txt" || true
    # The RSS table: process, CPU %, RSS start/middle/end/max, slope.
    sed -n '/^process/,/^all graph processes/p' "$work/$name/table.txt"
    if [ -f "$work/$name/latency_windows.csv" ]; then
      echo "latency per window (listener): t_s poses p50 p90 p99 max [ms]"
      tail -n +2 "$work/$name/latency_windows.csv" | tr ',' ' ' | sed 's/^/  /'
    fi
  done
  # The issue's memory target: < 1 MiB/min per process in the soak.
  if [ -f "$work/soak_1x/table.txt" ]; then
    awk '/^process/ { on = 1; next } on && /^all graph/ { on = 0 } on && NF == 7 && $7 + 0 >= 1.0 { bad = bad " " $1 }
      END { if (bad != "") { print "\nRSS slope >= 1 MiB/min:" bad; exit 1 } else print "\nRSS slope < 1 MiB/min for every process" }' \
      "$work/soak_1x/table.txt" || status=1
  fi
} | tee "$summary"

if command -v gnuplot > /dev/null && [ -f "$work/soak_1x/samples.csv" ]; then
  plots=""
  for n in $(awk -F, 'NR > 1 && !s[$3]++ { print $3 }' "$work/soak_1x/samples.csv"); do
    awk -F, -v n="$n" 'NR > 1 && $3 == n { print $1 / 60, $7 }' "$work/soak_1x/samples.csv" > "$work/rss_$n.dat"
    plots+="'$work/rss_$n.dat' using 1:2 with lines lw 2 title '$n', "
  done
  lat=$work/soak_1x/latency_windows.csv
  gnuplot << EOF
set terminal pngcairo size 1000,700 font ",10" noenhanced
set output '$work/soak.png'
set multiplot layout 2,1 title "lmsckf graph soak: real-time looped replay, $(nproc) cores"
set grid
set key outside right
set ylabel "RSS [MiB]"
set yrange [0:*]
plot ${plots%, }
set xlabel "minutes since launch"
set ylabel "latency per minute [ms]"
set datafile separator ","
plot '$lat' every ::1 using (\$1/60):3 with linespoints lw 2 title 'p50', '' every ::1 using (\$1/60):5 with linespoints lw 2 title 'p99', '' every ::1 using (\$1/60):6 with linespoints lw 2 title 'max'
unset multiplot
EOF
  echo "(plot: $work/soak.png)"
fi
exit $status
