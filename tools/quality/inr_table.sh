#!/usr/bin/env bash
# The INR quality table of docs/inr.md: built-in scenes x photon levels x noise seeds, through
# the simulator's PSF (and the real DiffuserCam PSF of ../shared when present), each
# reconstructed by FISTA-TV at its best of five weights (chosen on the truth: a generous
# baseline), averaged FISTA, and `--method inr` with the default `--preset auto` (the plan).
#   tools/quality/inr_table.sh STINR WORKDIR [SEEDS] [PHOTONS] [SCENES] [SIZE] [PSFS]
# PSFS: "sim", "real" or "sim real" (the default: real only when ../shared is present).
# Prints one markdown row per case and a summary; every run's metrics JSON stays in WORKDIR.
set -u
S=$1
W=$2
SEEDS=${3:-"1 2"}
PHOTONS=${4:-"10 50 1000"}
SCENES=${5:-"hydra duck hand static"}
SIZE=${6:-"72 96"}
root=$(cd "$(dirname "$0")/../.." && pwd)
real="$root/../shared/data/diffusercam/psf_sample.tif"
mkdir -p "$W" && cd "$W" || exit 1
psfs="sim"
[ -f "$real" ] && psfs="sim real"
psfs=${7:-$psfs}
val() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j.get(sys.argv[2], ''))" "$@"; }
echo "| PSF | scene | photons | seed | FISTA-TV best (tv) | averaged FISTA | INR auto (solver) | INR - FISTA | moving px: INR / avg | motion EPE px (none) | seconds (INR) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for psf in $psfs; do for sc in $SCENES; do for ph in $PHOTONS; do for seed in $SEEDS; do
  d=${psf}_${sc}_${ph}_${seed}
  if [ ! -d "$d" ]; then
    if [ "$psf" = real ]; then
      # The real PSF box-downsampled by 16 (1200x1600 -> 75x100), background from its corner.
      "$S" simulate --scene "$sc" --frames 12 --size 75 100 --photons "$ph" --seed "$seed" --psf "$real" --downsample 16 \
        --bg corner --device cpu --out "$d" >/dev/null 2>&1 || { echo "simulate $d failed"; continue; }
    else
      "$S" simulate --scene "$sc" --frames 12 --size $SIZE --photons "$ph" --seed "$seed" --device cpu --out "$d" >/dev/null 2>&1 ||
        { echo "simulate $d failed"; continue; }
    fi
  fi
  best=-1 btv=""
  for tv in 1e-4 3e-4 1e-3 3e-3 1e-2; do
    [ -f "$d.fista_$tv.json" ] || "$S" reconstruct --psf "$d/psf.png" --meas "$d/meas" --gt "$d/gt" --method fista --tv "$tv" \
      --device cpu --out "$d.fista_$tv" --force --metrics-json "$d.fista_$tv.json" >/dev/null 2>&1
    p=$(val "$d.fista_$tv.json" psnr_mean)
    if /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > float(sys.argv[2]) else 1)" "$p" "$best"; then best=$p btv=$tv; fi
  done
  [ -f "$d.avg.json" ] || "$S" reconstruct --psf "$d/psf.png" --meas "$d/meas" --gt "$d/gt" --method fista-avg --device cpu \
    --out "$d.avg" --force --metrics-json "$d.avg.json" >/dev/null 2>&1
  [ -f "$d.inr.json" ] || "$S" reconstruct --psf "$d/psf.png" --meas "$d/meas" --gt "$d/gt" --method inr --device cpu \
    --out "$d.inr" --force --metrics-json "$d.inr.json" >/dev/null 2>"$d.inr.log"
  /usr/bin/python3 - "$psf" "$sc" "$ph" "$seed" "$d.fista_$btv.json" "$btv" "$d.avg.json" "$d.inr.json" <<'PY'
import json, sys
psf, sc, ph, seed, ff, tv, fa, fi = sys.argv[1:]
f, a, i = (json.load(open(x)) for x in (ff, fa, fi))
solver = i.get("solver", "inr")
fmt = lambda j: "%.2f / %.3f" % (j["psnr_mean"], j["ssim_mean"])
mv = f"{i.get('psnr_moving', 0):.2f} / {a.get('psnr_moving', 0):.2f}"
epe = f"{i['motion_epe_px']:.2f} ({i['motion_epe_zero_px']:.2f})" if 'motion_epe_px' in i else "-"
print(f"| {psf} | {sc} | {ph} | {seed} | {fmt(f)} ({tv}) | {fmt(a)} | {fmt(i)} ({solver}) | {i['psnr_mean'] - f['psnr_mean']:+.2f} dB | {mv} | {epe} | {i['seconds_total']:.0f} |")
PY
done; done; done; done
