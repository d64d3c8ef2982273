#!/usr/bin/env bash
# End to end through the command line, at the release's defaults: the hand (rigid motion) at 10
# photons, 48x64, 8 frames, reconstructed by `--method inr` (the plan: the INR with its warm
# start from space-time TV's frames and validation) and by frame-by-frame FISTA-TV at the plan's
# weight. Pins the margins measured at this release: the INR's SSIM at least 0.015 above
# FISTA-TV's and its PSNR no more than 0.4 dB below (it measured 24.63 / 0.859 against 24.82 /
# 0.833: on this one scene the space-time start costs PSNR that the FISTA-TV start, 25.08 /
# 0.885, kept; the tuning split chose the space-time start, docs/space_time.md), its motion
# endpoint error on the object below 0.7 of no motion's (2.01 against 6.68 px).
#   e2e_auto.sh STINR TMPDIR
set -u
S=$1
T=$2
rm -rf "$T" && mkdir -p "$T" && cd "$T" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
num() { grep -o "\"$2\": [-0-9.e+]*" "$1" | head -1 | sed 's/.*: //'; }
$S simulate --scene hand --frames 8 --size 48 64 --photons 10 --seed 1 --device cpu --out sim >/dev/null || fail simulate
$S plan --psf sim/psf.png --meas sim/meas --json > plan.json || fail plan
grep -q '"solver": "inr"' plan.json || fail "the plan did not choose the INR: $(cat plan.json)"
tv=$(num plan.json tv)
$S reconstruct --psf sim/psf.png --meas sim/meas --gt sim/gt --method fista --tv "$tv" --device cpu --out fista \
  --metrics-json fista.json >/dev/null 2>&1 || fail "fista"
$S reconstruct --psf sim/psf.png --meas sim/meas --gt sim/gt --method inr --device cpu --out inr \
  --metrics-json inr.json >/dev/null 2>inr.log || fail "inr: $(tail -3 inr.log)"
grep -q "held-out loss" inr.log || fail "no validation in the INR's log"
grep -q "warm start's frames by space-time TV" inr.log || fail "the INR's warm start was not space-time TV's frames"
pf=$(num fista.json psnr_mean) sf=$(num fista.json ssim_mean)
pi=$(num inr.json psnr_mean) si=$(num inr.json ssim_mean)
epe=$(num inr.json motion_epe_px) zero=$(num inr.json motion_epe_zero_px)
echo "FISTA-TV $pf / $sf; INR $pi / $si; motion endpoint error $epe px (no motion $zero px)"
awk -v a="$pi" -v b="$pf" -v c="$si" -v d="$sf" -v e="$epe" -v z="$zero" 'BEGIN {
  if (!(a > b - 0.4)) { print "FAIL: INR PSNR " a " more than 0.4 dB below FISTA-TV " b; exit 1 }
  if (!(c > d + 0.015)) { print "FAIL: INR SSIM " c " not 0.015 above FISTA-TV " d; exit 1 }
  if (!(e >= 0 && e < 0.7 * z)) { print "FAIL: endpoint error " e " not below 0.7 of no motion " z; exit 1 }
}' || exit 1
echo "e2e_auto: passed"
