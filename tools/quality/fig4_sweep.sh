#!/usr/bin/env bash
# The paper's Fig. 4 at 50 photons: the INR's window (frames reconstructed together) and its
# encoding's top frequency swept on the built-in hydra, everything else at the plan's choice
# (`--preset auto --motion on`), beside FISTA-TV frame by frame at the weight for one frame's photons.
#   tools/quality/fig4_sweep.sh STINR WORKDIR [SEEDS] [ITERS] [SIZE] [FRAMES] [SCENE]
# Prints a markdown table (PSNR / SSIM / moving-pixel PSNR / seconds per run) and writes
# WORKDIR/fig4_montage.png: frame F/2 of the truth, FISTA-TV and every sweep point, one row per
# sweep (windows, then frequencies).
set -u
S=$1
W=$2
SEEDS=${3:-"1"}
ITERS=${4:-1000}
SIZE=${5:-"64 64"}
FRAMES=${6:-25}
SCENE=${7:-hydra}
WINDOWS="5 10 $FRAMES"
FREQS="2 4 8 16 32"
mkdir -p "$W" && cd "$W" || exit 1
val() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j.get(sys.argv[2], ''))" "$@"; }
row() {  # label json
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
j = json.load(open(sys.argv[2]))
print(f"| {sys.argv[1]} | {j['psnr_mean']:.2f} / {j['ssim_mean']:.3f} | {j['psnr_moving']:.2f} | {j['seconds_total']:.0f} |")
PY
}
mid=$(printf "%03d" $((FRAMES / 2)))
for seed in $SEEDS; do
  d=${SCENE}50_$seed
  [ -d "$d" ] || "$S" simulate --scene "$SCENE" --frames "$FRAMES" --size $SIZE --photons 50 --seed "$seed" --device cpu --out "$d" >/dev/null
  echo "seed $seed: $SCENE, $FRAMES frames of ${SIZE/ /x}, 50 photons, $ITERS steps per window"
  echo "| run | PSNR / SSIM | moving-pixel PSNR | seconds |"
  echo "|---|---|---|---|"
  [ -f "$d.fista.json" ] || "$S" reconstruct --psf "$d/psf.png" --meas "$d/meas" --gt "$d/gt" --method fista \
      --tv "$("$S" plan --psf "$d/psf.png" --meas "$d/meas" --json | /usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['warm_start_tv'])")" \
      --device cpu --out "$d.fista" --force --metrics-json "$d.fista.json" >/dev/null 2>&1
  row "FISTA-TV (weight for one frame's photons)" "$d.fista.json"
  tiles_w="$d/gt/frame_$mid.png $d.fista/frame_$mid.png"
  tiles_f="$d/gt/frame_$mid.png $d.fista/frame_$mid.png"
  for win in $WINDOWS; do
    o=$d.win$win
    [ -f "$o.json" ] || "$S" reconstruct --psf "$d/psf.png" --meas "$d/meas" --gt "$d/gt" --method inr --motion on \
        --window "$win" --iters "$ITERS" --device cpu --out "$o" --force --metrics-json "$o.json" >/dev/null 2>"$o.log"
    row "INR, window $win" "$o.json"
    tiles_w="$tiles_w $o/frame_$mid.png"
  done
  for fq in $FREQS; do
    o=$d.freq$fq
    [ -f "$o.json" ] || "$S" reconstruct --psf "$d/psf.png" --meas "$d/meas" --gt "$d/gt" --method inr --motion on \
        --enc-max-freq "$fq" --iters "$ITERS" --device cpu --out "$o" --force --metrics-json "$o.json" >/dev/null 2>"$o.log"
    row "INR, $fq cycles" "$o.json"
    tiles_f="$tiles_f $o/frame_$mid.png"
  done
  # Two rows of equal length: pad the window row with the truth.
  nw=$(echo $tiles_w | wc -w) nf=$(echo $tiles_f | wc -w)
  while [ "$nw" -lt "$nf" ]; do tiles_w="$tiles_w $d/gt/frame_$mid.png"; nw=$((nw + 1)); done
  "$S" montage --out "fig4_montage_$seed.png" --rows 2 $tiles_w $tiles_f >/dev/null
done
