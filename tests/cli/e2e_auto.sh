#!/usr/bin/env bash
# End to end through the command line, at the release's defaults: the hand (rigid motion) at 10
# photons, 48x64, 8 frames. `--method inr` through the plan runs space-time TV (fista-st) at the
# plan's weights; frame-by-frame FISTA-TV runs at the plan's FISTA weight; the INR itself runs
# with --motion on (its warm start from space-time TV, validation). Pins the margins measured at
# this release: the plan's solver ahead of FISTA-TV by at least 0.05 dB PSNR and 0.01 SSIM (it
# measured 25.31 / 0.869 against 25.18 / 0.849), the INR's SSIM above FISTA-TV's (0.864) and its
# motion endpoint error on the object below half of no motion's (1.73 against 6.68 px).
#   e2e_auto.sh STINR TMPDIR
set -u
S=$1
T=$2
rm -rf "$T" && mkdir -p "$T" && cd "$T" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
num() { grep -o "\"$2\": [-0-9.e+]*" "$1" | head -1 | sed 's/.*: //'; }
$S simulate --scene hand --frames 8 --size 48 64 --photons 10 --seed 1 --device cpu --out sim >/dev/null || fail simulate
$S plan --psf sim/psf.png --meas sim/meas --json > plan.json || fail plan
grep -q '"solver": "fista-st"' plan.json || fail "the plan did not choose space-time TV: $(cat plan.json)"
tv=$(num plan.json tv)
$S reconstruct --psf sim/psf.png --meas sim/meas --gt sim/gt --method fista --tv "$tv" --device cpu --out fista \
  --metrics-json fista.json >/dev/null 2>&1 || fail "fista"
$S reconstruct --psf sim/psf.png --meas sim/meas --gt sim/gt --method inr --device cpu --out auto \
  --metrics-json auto.json >/dev/null 2>auto.log || fail "the plan's solver: $(tail -3 auto.log)"
grep -q '"solver": "fista-st"' auto/run.json || fail "--method inr did not run the plan's fista-st: $(grep solver auto/run.json)"
$S reconstruct --psf sim/psf.png --meas sim/meas --gt sim/gt --method inr --motion on --device cpu --out inr \
  --metrics-json inr.json >/dev/null 2>inr.log || fail "inr: $(tail -3 inr.log)"
grep -q "held-out loss" inr.log || fail "no validation in the INR's log"
grep -q "warm start's frames by space-time TV" inr.log || fail "the INR's warm start was not space-time TV"
pf=$(num fista.json psnr_mean) sf=$(num fista.json ssim_mean)
pa=$(num auto.json psnr_mean) sa=$(num auto.json ssim_mean)
pi=$(num inr.json psnr_mean) si=$(num inr.json ssim_mean)
epe=$(num inr.json motion_epe_px) zero=$(num inr.json motion_epe_zero_px)
echo "FISTA-TV $pf / $sf; the plan (fista-st) $pa / $sa; INR $pi / $si; motion endpoint error $epe px (no motion $zero px)"
awk -v a="$pa" -v b="$pf" -v c="$sa" -v d="$sf" -v si="$si" -v e="$epe" -v z="$zero" 'BEGIN {
  if (!(a > b + 0.05)) { print "FAIL: the plan PSNR " a " not 0.05 dB above FISTA-TV " b; exit 1 }
  if (!(c > d + 0.01)) { print "FAIL: the plan SSIM " c " not 0.01 above FISTA-TV " d; exit 1 }
  if (!(si > d)) { print "FAIL: INR SSIM " si " not above FISTA-TV " d; exit 1 }
  if (!(e >= 0 && e < 0.5 * z)) { print "FAIL: endpoint error " e " not below half of no motion " z; exit 1 }
}' || exit 1
echo "e2e_auto: passed"
