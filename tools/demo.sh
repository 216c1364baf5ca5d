#!/usr/bin/env bash
# The main job (README's first command): build, make (or reuse) the embedded
# synthetic low-light clip, run the four-process L-MSCKF graph on it over DDS
# with the replay in real time, then print the trajectory error and the
# odometry latency. Everything it writes goes to out/demo/.
#   tools/demo.sh [--rate realtime|lossless|<k>x] [--duration S]
set -euo pipefail
cd "$(dirname "$0")/.."
rate=realtime
duration=30
while [ $# -gt 0 ]; do
  case "$1" in
    --rate) rate=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    *) echo "usage: tools/demo.sh [--rate realtime|lossless|<k>x] [--duration S]" >&2; exit 2 ;;
  esac
done

tools/build.sh

out=out/demo
clip=$out/clip_${duration}s
mkdir -p "$out"
if [ ! -f "$clip/mav0/light_profile.csv" ]; then
  echo "== making the embedded synthetic clip (built-in 'demo' trajectory, difficult light, ${duration} s)"
  build/bin/lmsckf_synth --builtin demo --difficulty difficult --duration "$duration" --seed 7 --out "$clip" --force
fi
build/bin/lmsckf_dataset_info "$clip" | tail -n 4

echo "== running the graph (replay at '$rate'): enhancer, gyro-bias corrector, tracker, MSCKF backend, listener"
rm -f "$out/odometry.tum"
# Progress lines of the replay and the listener's running latency stay on the
# terminal; the full prefixed log of every process goes to out/demo/graph.log.
build/bin/lmsckf_launch launch_cfg/one_host.yaml --set dataset="$clip" --set rate="$rate" --set tum="$out/odometry.tum" \
  > "$out/graph.log" 2>&1 &
launch_pid=$!
trap 'kill -INT $launch_pid 2>/dev/null || true' INT TERM
tail -n +1 -f "$out/graph.log" --pid=$launch_pid | stdbuf -oL tr '\r' '\n' | grep --line-buffered -E "^\[(replay|odom_listener)\]" || true
wait $launch_pid

echo "== trajectory error of the graph's odometry against the ground truth"
build/bin/lmsckf_eval --est "$out/odometry.tum" --gt "$clip" --name demo --align posyaw
echo "== summary"
tr '\r' '\n' < "$out/graph.log" | grep -E "replay summary|odom_listener summary" || true
