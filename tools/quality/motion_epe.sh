#!/usr/bin/env bash
# The Motion MLP's endpoint error against the simulator's true motion, on the object: built-in
# scenes x photon levels x seeds, each reconstructed by `--method inr --motion on` (the plan's
# model with a Motion MLP). Prints one markdown row per case.
#   tools/quality/motion_epe.sh STINR WORKDIR [SEEDS] [PHOTONS] [SCENES] [SIZE] [FRAMES] [ITERS]
set -u
S=$1
W=$2
SEEDS=${3:-"1"}
PHOTONS=${4:-"50"}
SCENES=${5:-"hand duck hydra"}
SIZE=${6:-"72 96"}
FRAMES=${7:-12}
ITERS=${8:-}
mkdir -p "$W" && cd "$W" || exit 1
echo "| scene | photons | seed | endpoint error on the object (px) | no motion (px) | object pixels | PSNR / SSIM | seconds |"
echo "|---|---|---|---|---|---|---|---|"
for sc in $SCENES; do for ph in $PHOTONS; do for seed in $SEEDS; do
  d=${sc}_${ph}_${seed}
  [ -d "$d" ] || "$S" simulate --scene "$sc" --frames "$FRAMES" --size $SIZE --photons "$ph" --seed "$seed" --device cpu \
      --out "$d" >/dev/null || { echo "simulate $d failed"; continue; }
  [ -f "$d.inr.json" ] || "$S" reconstruct --psf "$d/psf.png" --meas "$d/meas" --gt "$d/gt" --method inr --motion on \
      ${ITERS:+--iters $ITERS} --device cpu --out "$d.inr" --force --metrics-json "$d.inr.json" >/dev/null 2>"$d.inr.log"
  "$S" eval --gt "$d/gt" --rec "$d.inr" --json > "$d.eval.json" || continue
  /usr/bin/python3 - "$sc" "$ph" "$seed" "$d.eval.json" "$d.inr.json" <<'PY'
import json, sys
sc, ph, seed, fe, fi = sys.argv[1:]
e, i = json.load(open(fe)), json.load(open(fi))
print(f"| {sc} | {ph} | {seed} | {e['motion_epe_px']:.2f} | {e['motion_epe_zero_px']:.2f} | {e['motion_pixels']:.0f} | "
      f"{i['psnr_mean']:.2f} / {i['ssim_mean']:.3f} | {i['seconds_total']:.0f} |")
PY
done; done; done
