#!/usr/bin/env bash
# Graph benchmark (issue 8): the one-host DDS graph (launch_cfg/one_host.yaml:
# replay, enhancer, gyro-bias corrector, tracker, MSCKF backend, odometry
# listener) on a synthetic difficult low-light clip replayed in real time.
# Every --interval seconds it samples each process's CPU time (utime+stime,
# /proc/PID/stat) and resident memory (VmRSS, /proc/PID/status); at the end
# it prints one table: CPU % of one core and RSS per process, the message
# counts of the replay and of every component (their last /lmsckf/status,
# collected by lmsckf_status --final) checked hop by hop, and the listener's
# latency (image scheduled by the replay -> odometry received).
# Exit status: 0 when no message was dropped or lost anywhere, 1 otherwise,
# 2 on a usage or setup error.
#
#   tools/bench_graph.sh [--duration S] [--dataset DIR] [--build DIR] [--work DIR]
#                        [--graph FILE] [--domain N] [--interval S] [--drain S]
#                        [--plot [PNG]] [--secure] [--rate R] [--loop N]
#                        [--inject SPEC] [--stats-every S] [--stages] [--warmup S] [--shed-ok]
#   --duration S   clip length when the clip is generated (default 60)
#   --dataset DIR  replay this EuRoC-layout folder instead of the synthetic clip
#   --build DIR    build folder with bin/ (default build)
#   --work DIR     clip cache and outputs (default BUILD/bench_graph); the clip
#                  (lmsckf_synth --builtin demo --difficulty difficult --seed 7)
#                  is made once per duration and reused
#   --graph FILE   graph file (default launch_cfg/one_host.yaml)
#   --domain N     DDS domain (default 100 + PID % 100, apart from other graphs)
#   --drain S      after the replay ends, S seconds for frames in flight (default 1)
#   --plot [PNG]   also draw RSS and CPU over time with gnuplot (default
#                  docs/img/bench_graph.png)
#   --secure       run GRAPH and then its DDS-Security variant (GRAPH without
#                  .yaml + _secure.yaml, keystore made in WORK/keystore by
#                  tools/security/create_keystore.sh) on the same clip; outputs
#                  in WORK/plain and WORK/secure, comparison in WORK/secure_vs_plain.txt
#   --rate R       replay rate: realtime (default) or <k>x
#   --loop N       play the clip N times (lmsckf_replay --loop; default 1)
#   --inject SPEC  faults for the replay (lmsckf_replay --inject, e.g. burst=20:2:4)
#   --stats-every S  a second lmsckf_odom_listener beside the graph prints latency
#                  percentiles per S-second window, collected in
#                  WORK/latency_windows.csv (default 0 = off; not with --secure)
#   --stages       that listener also measures the latency at /cam0/image_raw
#                  (how late the replay itself published)
#   --warmup S     the RSS slope leaves out the first S s of the run (default 10)
#   --shed-ok      dropped messages pass when every one is counted (0 lost):
#                  the overload runs of tools/soak.sh
# Outputs in WORK: samples.csv (t_s,phase,process,pid,cpu_s,cpu_pct,rss_mib),
# graph.log (every process's output), status_final.txt, odometry.tum, table.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)

usage() {
  sed -n '/^#   tools\/bench_graph.sh/,/^# Outputs/p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
duration=60
dataset=""
build=build
work=""
graph=launch_cfg/one_host.yaml
domain=$((100 + $$ % 100))
interval=1
drain=1
plot=""
secure=0
rate=realtime
loop=1
inject=""
stats_every=0
stages=0
warmup=10
shed_ok=0
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    --dataset) dataset=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --graph) graph=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --interval) interval=$2; shift 2 ;;
    --drain) drain=$2; shift 2 ;;
    --plot)
      if [ $# -gt 1 ] && [ "${2#--}" = "$2" ]; then plot=$2; shift 2; else plot=docs/img/bench_graph.png; shift; fi ;;
    --secure) secure=1; shift ;;
    --rate) rate=$2; shift 2 ;;
    --loop) loop=$2; shift 2 ;;
    --inject) inject=$2; shift 2 ;;
    --stats-every) stats_every=$2; shift 2 ;;
    --stages) stages=1; shift ;;
    --warmup) warmup=$2; shift 2 ;;
    --shed-ok) shed_ok=1; shift ;;
    -h | --help) usage ;;
    *) echo "bench_graph: unknown argument '$1'" >&2; usage ;;
  esac
done
[ "$stats_every" = 0 ] || [ "$secure" = 0 ] || { echo "bench_graph: --stats-every is not made for --secure" >&2; exit 2; }
bin=$build/bin
for exe in lmsckf_launch lmsckf_replay lmsckf_stereo_enhancer lmsckf_gyro_bias_corrector lmsckf_feature_tracker \
  lmsckf_msckf_backend lmsckf_odom_listener lmsckf_status; do
  if [ ! -x "$bin/$exe" ]; then
    echo "bench_graph: $bin/$exe not built (cmake --build $build -j2)" >&2
    exit 2
  fi
done
work=${work:-$build/bench_graph}
mkdir -p "$work"
work=$(cd "$work" && pwd)
clk_tck=$(getconf CLK_TCK)
ncpu=$(nproc)

# ---- the clip -------------------------------------------------------------------
if [ -z "$dataset" ]; then
  [ -x "$bin/lmsckf_synth" ] || { echo "bench_graph: $bin/lmsckf_synth not built" >&2; exit 2; }
  dataset=$work/clip_difficult_${duration}s
  if [ ! -f "$dataset/mav0/light_profile.csv" ]; then
    echo "== making the ${duration} s synthetic difficult clip (once): $dataset"
    t0=$SECONDS
    "$bin/lmsckf_synth" --builtin demo --difficulty difficult --duration "$duration" --seed 7 --out "$dataset" \
      --force > "$work/synth.log" 2>&1 || { cat "$work/synth.log"; exit 2; }
    echo "   made in $((SECONDS - t0)) s"
  else
    echo "== reusing the clip $dataset"
  fi
fi
[ -d "$dataset/mav0" ] || { echo "bench_graph: $dataset has no mav0/" >&2; exit 2; }
dataset=$(cd "$dataset" && pwd)

bench_run() {
graph=$1 out=$2 keystore=${3:-}
# ---- one graph run: bench_run GRAPH OUT [KEYSTORE]; ok=1 when nothing was dropped or lost ----------
mkdir -p "$out"
log=$out/graph.log
csv=$out/samples.csv
status_txt=$out/status_final.txt
rm -f "$log" "$csv" "$status_txt" "$out/odometry.tum"
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
echo "== graph $graph on domain $domain, replay at $rate (x$loop${inject:+, inject $inject}); sampling every ${interval} s (load average $load_before)"
"$bin/lmsckf_status" --domain "$domain" --final ${keystore:+--keystore "$keystore"} > "$status_txt" 2> "$out/status.err" &
status_pid=$!
"$bin/lmsckf_launch" "$graph" --domain "$domain" --drain-s "$drain" --set dataset="$dataset" --set rate="$rate" \
  --set tum="$out/odometry.tum" ${keystore:+--set keystore="$keystore"} \
  $([ "$loop" = 1 ] || echo "--set loop=$loop") ${inject:+--set inject="$inject"} \
  > "$log" 2>&1 &
launch_pid=$!
windows_pid=""
if [ "$stats_every" != 0 ]; then
  # A second listener beside the graph's: latency per window (and, with --stages, at /cam0/image_raw).
  "$bin/lmsckf_odom_listener" --domain "$domain" --quiet --stats-every "$stats_every" \
    $([ "$stages" = 0 ] || echo --stages) > "$out/windows.log" 2>&1 &
  windows_pid=$!
fi
cleanup() {
  kill -INT "$launch_pid" 2> /dev/null || true
  kill -INT "$status_pid" 2> /dev/null || true
  [ -z "$windows_pid" ] || kill -INT "$windows_pid" 2> /dev/null || true
}
trap 'cleanup; exit 130' INT TERM
trap 'cleanup' EXIT  # never leave a graph running behind a failed script

declare -A pid_of last_ticks last_us cpu_pct_x10 rss_kib
echo "t_s,phase,process,pid,cpu_s,cpu_pct,rss_mib" > "$csv"
now_us() { local t=$EPOCHREALTIME; echo $((10#${t/./})); }
start_us=$(now_us)
interval_us=$(awk -v s="$interval" 'BEGIN { printf "%d", s * 1e6 }')
phase=startup
replay_gone=0
next_us=$start_us
next_progress=5
while kill -0 "$launch_pid" 2> /dev/null; do
  # Who runs now (restarted components get a new pid): the launcher's "started" lines.
  while read -r name pid; do pid_of[$name]=$pid; done < <(sed -n 's/^\[launch\] started \([A-Za-z0-9_]*\) (pid \([0-9]*\)).*/\1 \2/p' "$log")
  if [ "$phase" = startup ] && grep -q '^\[replay\] replay: loop' "$log"; then phase=run; fi
  t_us=$(now_us)
  t_rel_us=$((t_us - start_us))
  for name in "${!pid_of[@]}"; do
    pid=${pid_of[$name]}
    stat=$(cat "/proc/$pid/stat" 2> /dev/null) || {
      [ "$name" = replay ] && [ "$phase" != startup ] && replay_gone=1
      continue
    }
    rest=${stat##*) }
    read -r -a f <<< "$rest"
    if [ "${f[0]}" = Z ]; then
      [ "$name" = replay ] && [ "$phase" != startup ] && replay_gone=1
      continue
    fi
    ticks=$((f[11] + f[12]))
    rss=""
    while read -r k v _; do
      if [ "$k" = VmRSS: ]; then rss=$v; break; fi
    done < "/proc/$pid/status" 2> /dev/null || true
    [ -n "$rss" ] || continue
    key=$name:$pid
    pct=""
    if [ -n "${last_ticks[$key]:-}" ]; then
      dt=$((t_us - last_us[$key]))
      if [ "$dt" -gt 0 ]; then
        cpu_pct_x10[$name]=$(((ticks - last_ticks[$key]) * 1000000000 / (clk_tck * dt)))
        pct=$((cpu_pct_x10[$name] / 10)).$((cpu_pct_x10[$name] % 10))
      fi
    fi
    last_ticks[$key]=$ticks
    last_us[$key]=$t_us
    rss_kib[$name]=$rss
    printf '%d.%03d,%s,%s,%s,%d.%02d,%s,%d.%03d\n' $((t_rel_us / 1000000)) $((t_rel_us / 1000 % 1000)) "$phase" \
      "$name" "$pid" $((ticks / clk_tck)) $((ticks % clk_tck * 100 / clk_tck)) "$pct" $((rss / 1024)) \
      $((rss % 1024 * 1000 / 1024)) >> "$csv"
  done
  [ "$phase" = run ] && [ "$replay_gone" = 1 ] && phase=drain
  if [ $((t_rel_us / 1000000)) -ge "$next_progress" ]; then
    next_progress=$((next_progress + 5))
    rp=$(grep '^\[replay\] replay: loop' "$log" | tail -n 1 | sed 's/.*frame \([0-9]*\/[0-9]*\) (\([0-9]*%\)).*/\2 (frame \1)/' || true)
    lat=$(grep '^\[odom_listener\] odom_listener: .*latency' "$log" | tail -n 1 | sed 's/.*latency /latency /' || true)
    procs=""
    for name in $(printf '%s\n' "${!rss_kib[@]}" | sort); do
      c=${cpu_pct_x10[$name]:-0}
      procs+=" ${name%%_*} $((c / 10))%/$((rss_kib[$name] / 1024))M"
    done
    echo "[bench $((t_rel_us / 1000000)) s] $phase | replay ${rp:-starting} | ${lat:-no odometry yet} |$procs"
  fi
  next_us=$((next_us + interval_us))
  sleep_us=$((next_us - $(now_us)))
  if [ "$sleep_us" -gt 0 ]; then
    # Pacing the sampler, not synchronization.
    sleep "$(printf '%d.%06d' $((sleep_us / 1000000)) $((sleep_us % 1000000)))"
  fi
done
wait "$launch_pid" && launch_rc=0 || launch_rc=$?
kill -INT "$status_pid" 2> /dev/null || true
wait "$status_pid" || true
if [ -n "$windows_pid" ]; then
  kill -INT "$windows_pid" 2> /dev/null || true
  wait "$windows_pid" || true
fi
trap - INT TERM EXIT
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

# ---- table ----------------------------------------------------------------------
replay_line=$(grep -a 'replay summary:' "$log" | tail -n 1 || true)
listener_line=$(grep -a 'odom_listener summary:' "$log" | tail -n 1 || true)
restarts=$(grep -c '^\[launch\] .*: restart ' "$log" || true)
table=$out/table.txt
{
  echo "== lmsckf graph benchmark: $(basename "$graph"), replay $rate x$loop${inject:+ (inject $inject)}, clip $dataset"
  echo "   $(date -u '+%Y-%m-%d %H:%M UTC'), $ncpu cores, load average before $load_before, after $load_after"
  # Per process: CPU over the publishing phase (replay's first progress line to its exit), RSS at start / middle /
  # end of that phase, max over the process's life, slope of a least-squares line through the phase's RSS after
  # its first 10 s (warm-up), in MiB per minute.
  awk -F, -v warmup="$warmup" -v order="replay stereo_enhancer gyro_bias_corrector feature_tracker msckf_backend odom_listener" '
    NR == 1 { next }
    {
      n = $3; if (!(n in seen)) { seen[n] = 1; names[++nn] = n }
      if ($7 + 0 > max[n]) max[n] = $7 + 0
      if ($2 != "run") next
      t = $1 + 0; r = $7 + 0
      k = ++cnt[n]; T[n, k] = t; R[n, k] = r
      if ($4 == lastpid[n] && k > 1) { cpu[n] += $5 - lastcpu[n]; dur[n] += t - lastt[n] }
      lastpid[n] = $4; lastcpu[n] = $5; lastt[n] = t
    }
    END {
      printf "%-22s %9s %9s %9s %9s %9s %14s\n", "process", "CPU %", "RSS start", "middle", "end", "max", "RSS slope"
      printf "%-22s %9s %9s %9s %9s %9s %14s\n", "", "(1 core)", "[MiB]", "[MiB]", "[MiB]", "[MiB]", "[MiB/min]"
      m = split(order, o, " "); for (i = 1; i <= m; ++i) want[o[i]] = i
      for (i = 1; i <= nn; ++i) if (!(names[i] in want)) o[++m] = names[i]
      for (i = 1; i <= m; ++i) {
        n = o[i]; k = cnt[n]; if (!(n in seen)) continue
        if (k == 0) { printf "%-22s %9s\n", n, "(no samples in the publishing phase)"; continue }
        mid = int((k + 1) / 2)
        t0 = T[n, 1]; sx = sy = sxx = sxy = c = 0
        for (j = 1; j <= k; ++j) {
          if (T[n, k] - t0 > 2 * warmup && T[n, j] < t0 + warmup) continue
          x = T[n, j] / 60.0; y = R[n, j]; sx += x; sy += y; sxx += x * x; sxy += x * y; ++c
        }
        slope = (c > 1 && c * sxx - sx * sx > 0) ? (c * sxy - sx * sy) / (c * sxx - sx * sx) : 0
        pct = dur[n] > 0 ? 100.0 * cpu[n] / dur[n] : 0
        printf "%-22s %9.1f %9.1f %9.1f %9.1f %9.1f %+14.2f\n", n, pct, R[n, 1], R[n, mid], R[n, k], max[n], slope
        total += pct
      }
      printf "%-22s %9.1f   (of %d cores = %.0f %%)\n", "all graph processes", total, '"$ncpu"', 100 * '"$ncpu"'
    }' "$csv"
  echo
  # Messages, hop by hop: received = what the upstream published.
  awk -v replay="$replay_line" -v listener="$listener_line" -v restarts="$restarts" -v rate="$rate" -v shed_ok="$shed_ok" '
    function num(s, re,   m) { return match(s, re) ? substr(s, RSTART, RLENGTH) + 0 : -1 }
    function after(s, key,   i, t) { i = index(s, key); if (!i) return -1; t = substr(s, i + length(key)); return t + 0 }
    $2 == "alive" { next }
    NF >= 9 {
      n = $1; have[n] = 1; in_[n] = $6; out[n] = $7; drops[n] = $8; det[n] = ""
      for (i = 10; i <= NF; ++i) {
        if (!split($i, kv, "=")) continue
        d[n, kv[1]] = kv[2]
        if (kv[1] ~ /(_drops|^bad_input|^dropped|^released_by_timeout|^transport_lost)$/) det[n] = det[n] " " $i
      }
    }
    END {
      bad = 0
      frames = after(replay, "summary: " rate ", "); if (frames < 0) frames = after(replay, "summary: lossless, ")
      imu = after(replay, "skipped), "); rdrop = after(replay, "; dropped "); late = after(replay, ", late ")
      if (replay == "") { print "replay summary: MISSING (the replay did not finish)"; bad = 1 }
      else printf "replay: published %d frames (%d images), %d IMU samples; dropped %d, late (>20 ms behind) %d\n", frames, 2 * frames, imu, rdrop, late
      if (rdrop != 0) bad = 1
      printf "%-20s %-42s %-12s %7s %5s  %s\n", "component", "received (expected)", "published", "dropped", "lost", "details"
      split("stereo_enhancer gyro_bias_corrector feature_tracker msckf_backend", comps, " ")
      img_src = have["stereo_enhancer"] ? 2 * out["stereo_enhancer"] : 2 * frames
      for (c = 1; c <= 4; ++c) {
        n = comps[c]
        if (!have[n]) { printf "%-20s (no status received)\n", n; bad = 1; continue }
        # The status column "drops" repeats the queue_drops detail of the enhancer: counted once.
        q = d[n, "queue_drops"] > drops[n] ? d[n, "queue_drops"] : drops[n]
        dropped = q + d[n, "pair_drops"] + d[n, "order_drops"] + d[n, "bad_input"] + d[n, "dropped"]
        if (n == "stereo_enhancer") { want = 2 * frames; rx = sprintf("%d img (%d)", in_[n], want); lost = want - in_[n]; pub = out[n] " pairs" }
        if (n == "gyro_bias_corrector") { want = imu; rx = sprintf("%d imu (%d)", in_[n], want); lost = want - in_[n]; pub = out[n] " bias" }
        if (n == "feature_tracker" || n == "msckf_backend") {
          want = n == "feature_tracker" ? img_src : out["feature_tracker"]
          unit = n == "feature_tracker" ? " img" : " feat"
          rx = sprintf("%d%s (%d) + %d imu", in_[n], unit, want, d[n, "imu_in"])
          lost = want - in_[n] + (imu - d[n, "imu_in"])
          if ((n, "bias_in") in d) { rx = rx sprintf(" + %d bias", d[n, "bias_in"]); lost += out["gyro_bias_corrector"] - d[n, "bias_in"] }
          pub = out[n] (n == "feature_tracker" ? " feat" : " odom")
        }
        # Samples DDS reported lost to the reader (history overwritten: on_sample_lost) are counted drops.
        tl = d[n, "transport_lost"] + 0; dropped += tl; lost -= tl
        if (lost != 0 || (dropped != 0 && !shed_ok)) bad = 1
        shed += dropped
        printf "%-20s %-42s %-12s %7d %5d %s\n", n, rx, pub, dropped, lost, det[n]
        if (d[n, "released_by_timeout"] > 0) print "   warning: " n " released " d[n, "released_by_timeout"] " frames by timeout"
      }
      poses = after(listener, "summary: ")
      if (listener == "") { print "odom_listener summary: MISSING"; bad = 1 }
      else {
        want = out["msckf_backend"]; lost = want - poses
        printf "%-20s %-42s %-12s %7d %5d\n", "odom_listener", sprintf("%d odom (%d)", poses, want), "", 0, lost
        if (lost != 0) bad = 1
      }
      if (restarts > 0) { print "restarts: " restarts; bad = 1 }
      print ""
      if (listener != "") {
        printf "latency image scheduled -> odometry received: p50 %.1f ms, p95 %.1f ms, p99 %.1f ms, max %.1f ms (%d poses)\n", after(listener, " p50 "), after(listener, " p95 "), after(listener, " p99 "), after(listener, " max "), poses
      }
      if (bad) print "RESULT: messages were dropped or lost (or a summary is missing)"
      else if (shed > 0) printf "RESULT: %d dropped, every one counted, 0 lost\n", shed
      else print "RESULT: 0 dropped, 0 lost"
      exit bad
    }' "$status_txt" && ok=1 || ok=0
} | tee "$table"
grep -q '^RESULT: .*0 lost$' "$table" && ok=1 || ok=0
if [ "$stats_every" != 0 ]; then
  # The listener's windows ("key value" pairs): one CSV row each, the keys of the first as the header.
  grep -a '^odom_listener window: ' "$out/windows.log" | sed 's/^.*window: //' | awk '
    NR == 1 { for (i = 1; i < NF; i += 2) printf "%s%s", (i > 1 ? "," : ""), $i; print "" }
    { for (i = 2; i <= NF; i += 2) printf "%s%s", (i > 2 ? "," : ""), $i; print "" }' > "$out/latency_windows.csv"
fi
echo "(samples: $csv; log: $log; launcher exit $launch_rc)"

}

if [ "$secure" = 1 ]; then
  # Plain and secure graph back to back on the same clip, then the comparison.
  keystore_dir=$work/keystore
  rm -rf "$keystore_dir"
  tools/security/create_keystore.sh "$keystore_dir" > /dev/null
  secure_graph=${graph%.yaml}_secure.yaml
  [ -f "$secure_graph" ] || { echo "bench_graph: no secure variant $secure_graph" >&2; exit 2; }
  bench_run "$graph" "$work/plain"
  ok_plain=$ok
  bench_run "$secure_graph" "$work/secure" "$keystore_dir"
  ok_secure=$ok
  ok=$((ok_plain * ok_secure))
  cmp_line() {  # the two tables' values of one measure
    awk -v what="$1" '
      FNR == 1 { f++ }
      what == "cpu" && /^all graph processes/ { v[f] = $4 }
      what == "rss" && NF == 7 && $2 ~ /^[0-9.]+$/ { v[f] += $6 }
      what ~ /^p/ && /^latency image scheduled/ { for (i = 1; i <= NF; ++i) if ($i == what) v[f] = $(i + 1) + 0 }
      END { printf "%s %s", v[1], v[2] }' "$work/plain/table.txt" "$work/secure/table.txt"
  }
  {
    echo "== plain vs secure (DDS-Security: PKI-DH, Access-Permissions, AES-GCM-GMAC; same clip, back to back)"
    read -r a b <<< "$(cmp_line cpu)"
    awk -v a="$a" -v b="$b" 'BEGIN { printf "CPU of all graph processes: plain %.1f %%, secure %.1f %% of one core (secure/plain %.3f)\n", a, b, b / a }'
    # CPU time per odometry pose (work-normalized: a starved run processes fewer frames).
    cpu_per_pose() {
      awk -F, -v poses="$(grep -a 'odom_listener summary:' "$1/graph.log" | tail -n 1 | sed 's/.*summary: \([0-9]*\) poses.*/\1/')" '
        NR > 1 { k = $3 ":" $4; if ($5 + 0 > c[k]) c[k] = $5 + 0 }
        END { for (k in c) t += c[k]; printf "%.2f %d", t, poses }' "$1/samples.csv"
    }
    read -r ta na <<< "$(cpu_per_pose "$work/plain")"
    read -r tb nb <<< "$(cpu_per_pose "$work/secure")"
    awk -v ta="$ta" -v na="$na" -v tb="$tb" -v nb="$nb" 'BEGIN { printf "CPU time per odometry pose: plain %.1f ms (%.1f s / %d), secure %.1f ms (%.1f s / %d) (secure/plain %.3f)\n", 1e3 * ta / na, ta, na, 1e3 * tb / nb, tb, nb, (tb / nb) / (ta / na) }'
    read -r a b <<< "$(cmp_line rss)"
    awk -v a="$a" -v b="$b" 'BEGIN { printf "max RSS summed over processes: plain %.1f MiB, secure %.1f MiB (+%.1f MiB)\n", a, b, b - a }'
    for p in p50 p95 p99; do
      read -r a b <<< "$(cmp_line $p)"
      awk -v p="$p" -v a="$a" -v b="$b" 'BEGIN { printf "latency %s: plain %.1f ms, secure %.1f ms (%+.1f ms)\n", p, a, b, b - a }'
    done
  } | tee "$work/secure_vs_plain.txt"
  work=$work/secure  # the plot, if asked for, is of the secure run
else
  bench_run "$graph" "$work"
fi

# ---- plot -----------------------------------------------------------------------
if [ -n "$plot" ]; then
  if ! command -v gnuplot > /dev/null; then
    echo "bench_graph: gnuplot not found, no plot" >&2
  else
    mkdir -p "$(dirname "$plot")"
    names=$(awk -F, 'NR > 1 && !s[$3]++ { print $3 }' "$csv")
    plots_rss="" plots_cpu=""
    for n in $names; do
      awk -F, -v n="$n" 'NR > 1 && $3 == n { print $1, ($6 == "" ? "NaN" : $6), $7 }' "$csv" > "$work/plot_$n.dat"
      plots_rss+="'$work/plot_$n.dat' using 1:3 with lines lw 2 title '$n', "
      plots_cpu+="'$work/plot_$n.dat' using 1:2 with lines lw 2 title '$n', "
    done
    gnuplot <<EOF
set terminal pngcairo size 1000,700 font ",10" noenhanced
set output '$plot'
set multiplot layout 2,1 title "lmsckf graph, real-time replay of $(basename "$dataset") ($ncpu shared cores)"
set grid
set key outside right
set ylabel "RSS [MiB]"
set yrange [0:*]
plot ${plots_rss%, }
set xlabel "time since launch [s]"
set ylabel "CPU [% of one core]"
plot ${plots_cpu%, }
unset multiplot
EOF
    echo "(plot: $plot)"
  fi
fi
[ "$ok" = 1 ]
