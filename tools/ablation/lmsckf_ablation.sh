#!/usr/bin/env bash
# Ablation of L-MSCKF like the paper's comparison: for each sequence, runs
#   plain MSCKF        lmsckf_run --no-enhance --no-bias-correction
#   + enhancement      lmsckf_run --no-bias-correction
#   + bias correction  lmsckf_run --no-enhance
#   L-MSCKF            lmsckf_run
# scores every trajectory with lmsckf_eval (posyaw alignment by default) and
# prints one markdown table of translation ATE RMSE [m] per sequence + mean,
# then coverage / divergence and timing tables.
#
# usage: tools/ablation/lmsckf_ablation.sh [-b BIN_DIR] [-c CONFIG] [-o OUT_DIR] [-j JOBS]
#            [-a ALIGN] [-x "extra lmsckf_run args"] [-r] DATASET_DIR...
# -r reuses runs already in OUT_DIR (a finished <seq>_<variant>.log with a trajectory).
# Each DATASET_DIR is a EuRoC folder with ground truth (mav0/state_groundtruth_estimate0/data.csv);
# its name is the sequence name in the table.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="$here/build/bin"
config="$here/launch_cfg/params/pipeline.yaml"
out="ablation_out"
jobs=1
align=posyaw
extra=""
reuse=0
while getopts "b:c:o:j:a:x:rh" opt; do
  case $opt in
    b) bin="$OPTARG" ;;
    c) config="$OPTARG" ;;
    o) out="$OPTARG" ;;
    j) jobs="$OPTARG" ;;
    a) align="$OPTARG" ;;
    x) extra="$OPTARG" ;;
    r) reuse=1 ;;
    h | *) sed -n "2,17p" "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [ $# -eq 0 ]; then
  echo "lmsckf_ablation: no dataset given" >&2
  sed -n "2,17p" "$0" >&2
  exit 2
fi
for b in lmsckf_run lmsckf_eval; do
  [ -x "$bin/$b" ] || { echo "lmsckf_ablation: $bin/$b not found (build it, or pass -b BIN_DIR)" >&2; exit 1; }
done
[ -f "$config" ] || { echo "lmsckf_ablation: config $config not found" >&2; exit 1; }
mkdir -p "$out"

variants=(plain enhance bias lmsckf)
declare -A flags=([plain]="--no-enhance --no-bias-correction" [enhance]="--no-bias-correction" [bias]="--no-enhance" [lmsckf]="")
declare -A title=([plain]="plain MSCKF" [enhance]="+ enhancement" [bias]="+ bias correction" [lmsckf]="L-MSCKF")

# One job line per (sequence, variant).
joblist="$out/jobs.txt"
: > "$joblist"
names=()
for d in "$@"; do
  [ -d "$d" ] || { echo "lmsckf_ablation: $d is not a folder" >&2; exit 1; }
  n="$(basename "$(cd "$d" && pwd)")"
  [ "$n" = mav0 ] && n="$(basename "$(cd "$d/.." && pwd)")"
  names+=("$n")
  for v in "${variants[@]}"; do
    echo "$d $n $v" >> "$joblist"
  done
done

export bin config out extra reuse
export flags_plain="${flags[plain]}" flags_enhance="${flags[enhance]}" flags_bias="${flags[bias]}" flags_lmsckf=""
# xargs runs a fresh bash per job: pass the flags through the environment.
run_job() {
  local d="$1" n="$2" v="$3" f
  f="flags_$v"
  if [ "$reuse" = 1 ] && [ -s "$out/${n}_$v.tum" ] && grep -q "^trajectory:" "$out/${n}_$v.log" 2>/dev/null; then
    echo "reused $n $v" >&2
    return 0
  fi
  # shellcheck disable=SC2086
  if "$bin/lmsckf_run" --dataset "$d" --config "$config" --out "$out/${n}_$v.tum" --quiet ${!f} $extra \
      > "$out/${n}_$v.log" 2>&1; then
    echo "done $n $v" >&2
  else
    echo "FAILED $n $v (see $out/${n}_$v.log)" >&2
  fi
}
export -f run_job
xargs -P "$jobs" -L 1 bash -c 'run_job "$0" "$1" "$2"' < "$joblist"

# Score each variant (one lmsckf_eval call per variant, all sequences).
declare -A ate cov resets
while read -r d n v; do
  if [ ! -s "$out/${n}_$v.tum" ]; then
    ate[$n,$v]="no output"
    cov[$n,$v]="-"
    continue
  fi
  gt="$d"
  if "$bin/lmsckf_eval" --est "$out/${n}_$v.tum" --gt "$gt" --name "$n" --align "$align" \
      --csv "$out/${n}_$v.csv" > "$out/${n}_$v.eval.md" 2> "$out/${n}_$v.eval.err"; then
    row="$(sed -n 2p "$out/${n}_$v.csv")"
    ate[$n,$v]="$(echo "$row" | awk -F, '{printf "%.3f", $7}')"
    cov[$n,$v]="$(echo "$row" | awk -F, '{printf "%.1f / %.1f", 100*$4, 100*$5}')"
  else
    ate[$n,$v]="eval failed"
    cov[$n,$v]="-"
  fi
  resets[$n,$v]="$(grep -o 'divergences [0-9]*, resets [0-9]*' "$out/${n}_$v.log" | tr -d ',' | awk '{print $2 "/" $4}' || true)"
done < "$joblist"

echo "Translation ATE RMSE [m] after $align alignment"
echo
printf "| sequence |"; for v in "${variants[@]}"; do printf " %s |" "${title[$v]}"; done; echo
printf "|---|"; for v in "${variants[@]}"; do printf -- "---:|"; done; echo
for n in "${names[@]}"; do
  printf "| %s |" "$n"
  for v in "${variants[@]}"; do printf " %s |" "${ate[$n,$v]}"; done
  echo
done
printf "| **mean** |"
for v in "${variants[@]}"; do
  m="$(for n in "${names[@]}"; do echo "${ate[$n,$v]}"; done | awk '/^[0-9.]+$/ {s += $1; k++} END {if (k == NR && k > 0) printf "%.3f", s / k; else printf "n/a (%d of %d)", k, NR}')"
  printf " **%s** |" "$m"
done
echo
echo
echo "Coverage % of the GT span / after the first pose; divergences/resets"
echo
printf "| sequence |"; for v in "${variants[@]}"; do printf " %s |" "${title[$v]}"; done; echo
printf "|---|"; for v in "${variants[@]}"; do printf -- "---:|"; done; echo
for n in "${names[@]}"; do
  printf "| %s |" "$n"
  for v in "${variants[@]}"; do printf " %s; %s |" "${cov[$n,$v]}" "${resets[$n,$v]:--}"; done
  echo
done
echo
echo "L-MSCKF per-frame CPU time (one core, PNG decoding excluded) [ms]"
echo
echo "| sequence | enhance mean | track mean | gyro_bias mean | backend mean / p99 | pipeline mean / p99 | RTF (CPU) |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for n in "${names[@]}"; do
  log="$out/${n}_lmsckf.log"
  [ -f "$log" ] || continue
  awk -v n="$n" -F'|' '
    /^\| enhance /   {e = $3}
    /^\| track /     {t = $3}
    /^\| gyro_bias / {g = $3}
    /^\| backend /   {b = $3 "/" $4}
    /^\| pipeline /  {p = $3 "/" $4}
    /real-time factor/ {split($0, a, "CPU "); split(a[2], c, "x"); r = c[1]}
    END {gsub(/ /, "", e); gsub(/ /, "", t); gsub(/ /, "", g); gsub(/ /, "", b); gsub(/ /, "", p);
         printf "| %s | %s | %s | %s | %s | %s | %sx |\n", n, e, t, g, b, p, r}' "$log"
done
