#!/usr/bin/env bash
# Light sweep: features per frame, share of outliers against the generator's
# truth, and ATE, raw against enhanced, per light level of a staircase clip
# made by lmsckf_synth (light: {staircase: [...]}, docs/synth.md).
#
# usage: tools/ablation/lmsckf_light_sweep.sh -s SYNTH_YAML -d DATASET [-o OUT_DIR] [-b BIN_DIR]
#            [-c PIPELINE_YAML] [-n NAME] [-p PNG] [-r]
# -r re-scores the runs already in OUT_DIR.
# SYNTH_YAML is the SynthConfig that made DATASET (lmsckf_track --synth-truth needs it).
# Writes OUT_DIR/sweep.csv (one row per light level and variant), prints a markdown
# table and, with -p, draws a PNG (gnuplot). Raw = the tracker on the camera images
# (lmsckf_run --no-enhance); enhanced = after the pipeline's enhancer (the `enhance`
# section of PIPELINE_YAML). Both runs use the same bias correction.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="$here/build/bin"
config="$here/launch_cfg/params/pipeline.yaml"
out="light_sweep_out"
synth="" data="" png="" name="light sweep" reuse=0
while getopts "s:d:o:b:c:n:p:rh" opt; do
  case $opt in
    s) synth="$OPTARG" ;; d) data="$OPTARG" ;; o) out="$OPTARG" ;; b) bin="$OPTARG" ;;
    c) config="$OPTARG" ;; n) name="$OPTARG" ;; p) png="$OPTARG" ;; r) reuse=1 ;;
    h | *) sed -n "2,14p" "$0"; exit 2 ;;
  esac
done
[ -n "$synth" ] && [ -n "$data" ] || { sed -n "2,14p" "$0" >&2; exit 2; }
[ -f "$synth" ] || { echo "lmsckf_light_sweep: $synth: no such file" >&2; exit 1; }
lp="$data/mav0/light_profile.csv"
[ -f "$lp" ] || lp="$data/light_profile.csv"
[ -f "$lp" ] || { echo "lmsckf_light_sweep: $data: no light_profile.csv (not a lmsckf_synth clip)" >&2; exit 1; }
for b in lmsckf_track lmsckf_run lmsckf_eval; do
  [ -x "$bin/$b" ] || { echo "lmsckf_light_sweep: $bin/$b not found" >&2; exit 1; }
done
mkdir -p "$out"
# The enhancer section of the pipeline file, for lmsckf_track --enhance.
python3 - "$config" "$out/enhance.yaml" <<'PY'
import sys, re
lines = open(sys.argv[1]).read().splitlines()
out, inside = [], False
for l in lines:
    if re.match(r'^enhance:\s*$', l): inside = True; continue
    if inside and l and not l.startswith((' ', '#')): break
    if inside: out.append(l[2:] if l.startswith('  ') else l)
open(sys.argv[2], 'w').write('\n'.join(out) + '\n')
PY
for v in raw enhanced; do
  [ $reuse = 1 ] && [ -f "$out/eval_$v.txt" ] && continue
  enh=()
  runflag=(--no-enhance)
  if [ $v = enhanced ]; then enh=(--enhance "$out/enhance.yaml"); runflag=(); fi
  echo "== $v: tracker against the truth" >&2
  "$bin/lmsckf_track" --dataset "$data" "${enh[@]}" --out "$out/track_$v.csv" --synth-truth "$synth" \
    --truth-out "$out/truth_$v.csv" > "$out/track_$v.log"
  echo "== $v: whole pipeline" >&2
  "$bin/lmsckf_run" --dataset "$data" --config "$config" "${runflag[@]}" --out "$out/run_$v.tum" > "$out/run_$v.log" 2>&1 || true
  "$bin/lmsckf_eval" --est "$out/run_$v.tum" --gt "$data" --name "run_$v" --align posyaw > "$out/eval_$v.txt" 2>&1 || true
done
# Per level: frames whose light is within 2 % of a level (ramps excluded).
python3 - "$out" "$name" "$lp" <<'PY'
import sys, csv, re, os, math
out, name, lp = sys.argv[1], sys.argv[2], sys.argv[3]
# Raw mean grey of cam0 per frame (the generator's light_profile.csv), to say how dark a level really is.
grey = {}
for l in open(lp):
    if not l.startswith('#'):
        f = l.strip().split(',')
        if len(f) >= 3: grey[f[0]] = float(f[2])
def rows(f):
    with open(f) as h:
        r = csv.reader(l for l in h if not l.startswith('#'))
        hdr = next(r); return [dict(zip(hdr, x)) for x in r]
res = []
for v in ('raw', 'enhanced'):
    trk = {r['t_ns']: r for r in rows(f'{out}/track_{v}.csv')}
    tru = rows(f'{out}/truth_{v}.csv')
    lv = {}
    for t in tru:
        L = float(t['light'])
        key = None
        for k in lv:
            if abs(L - k) <= 0.02 * k: key = k
        if key is None:
            key = L; lv[key] = []
        lv[key].append((t, trk.get(t['t_ns'])))
    m = re.search(r'^\| run_%s \| \d+ \| [0-9.]+ \| ([0-9.]+) \|' % v, open(f'{out}/eval_{v}.txt').read(), re.M)
    ate = m.group(1) if m else 'n/a'
    for L, fr in lv.items():
        if len(fr) < 20: continue  # ramps
        st = [int(x[1]['features_out_stereo']) for x in fr if x[1]]
        obs = sum(int(x[0]['observations']) + int(x[0]['stereo']) for x in fr)
        bad = sum(int(x[0]['bad_cam0']) + int(x[0]['bad_cam1']) for x in fr)
        noise = [float(x[1]['noise_sigma_cam0']) for x in fr if x[1]]
        g = [grey[x[0]['t_ns']] for x in fr if x[0]['t_ns'] in grey]
        st.sort()
        res.append((L, v, len(fr), sum(st) / len(st), st[len(st) // 10], 100.0 * bad / max(obs, 1), sum(noise) / len(noise), ate,
                    sum(g) / len(g) if g else float('nan')))
res.sort(key=lambda r: (-r[0], r[1]))
with open(f'{out}/sweep.csv', 'w') as f:
    f.write('light,variant,frames,stereo_mean,stereo_p10,outlier_obs_pct,noise_sigma_cam0,ate_rmse_m,raw_mean_grey\n')
    for r in res: f.write('%.4f,%s,%d,%.1f,%d,%.3f,%.2f,%s,%.1f\n' % r)
print(f'### {name}\n\n| light | raw mean grey | variant | frames | stereo features (mean / p10) | outlier observations | noise sigma (grey) |\n|---:|---:|---|---:|---:|---:|---:|')
for r in res: print('| %.0f %% | %.1f | %s | %d | %.1f / %d | %.2f %% | %.1f |' % (r[0] * 100, r[8], r[1], r[2], r[3], r[4], r[5], r[6]))
for v in ('raw', 'enhanced'):
    s = open(f'{out}/track_{v}.log').read()
    m = re.search(r'tracks with >= 2 checked observations: (\d+), RMS reprojection error > [0-9.]+ px: \d+ \(([0-9.e+-]+) %\)', s)
    ate = [r[7] for r in res if r[1] == v][0]
    print(f'\n{v}: ATE RMSE (posyaw) {ate} m; tracks with RMS reprojection > 2 px: ' + (m.group(2) + ' %' if m else 'n/a'), end='')
print()
PY
if [ -n "$png" ]; then
  awk -F, 'NR>1 && $2=="raw"{print $1*100, $4, $5}' "$out/sweep.csv" > "$out/raw.dat"
  awk -F, 'NR>1 && $2=="enhanced"{print $1*100, $4, $5}' "$out/sweep.csv" > "$out/enh.dat"
  gnuplot -e "raw='$out/raw.dat'; enh='$out/enh.dat'; out='$png'; ttl='$name'" "$here/tools/plots/light_sweep.gp"
  echo "plot: $png" >&2
fi
