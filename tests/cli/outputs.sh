#!/usr/bin/env bash
# reconstruct's outputs and preprocessing options (issue 11), each as a user would run it:
#   outputs.sh STINR TMPDIR
# Contents are checked with Debian's python3 + numpy when present (else only files and exit codes).
# Ends with "N passed, N failed".
set -u
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
have() { [ -e "$1" ] && ok || bad "missing $1"; }
PY=/usr/bin/python3
NUMPY=0
$PY -c "import numpy" 2>/dev/null && NUMPY=1
# check PYTHON-EXPRESSION MESSAGE: with numpy as np (skipped without numpy).
check() {
  [ $NUMPY = 1 ] || return 0
  if $PY -c "import numpy as np, json, sys; sys.exit(0 if ($1) else 1)"; then ok; else bad "$2"; fi
}

$S simulate --scene hand --frames 3 --size 32 48 --photons 300 --seed 3 --out sim >/dev/null 2>&1 || bad "simulate"
R="$S reconstruct --psf sim/psf.png --meas sim/meas"

# --save npy: recon.npy (F x H x W x C float32, unscaled) and loss.csv / loss.png for every method.
for m in fista fista-avg admm wiener udn; do
  it=""; [ $m != wiener ] && it="--iters 30"; [ $m = udn ] && it="--iters 60"
  $R --method $m $it --save npy --gt sim/gt --out r_$m --metrics-json r_$m.json >/dev/null 2>err.txt || bad "$m: $(tail -1 err.txt)"
  for f in recon.npy loss.csv loss.png frame_000.png; do have r_$m/$f; done
  [ ! -e r_$m/motion.npy ] && ok || bad "$m: motion.npy written"
  head -1 r_$m/loss.csv | grep -q "^batch,iteration,seconds,data_residual,objective,psnr,ssim,held_out$" && ok || bad "$m: loss.csv header"
  ! grep -qi "nan\|inf" r_$m/loss.csv && ok || bad "$m: NaN in loss.csv"
  check "np.load('r_$m/recon.npy').shape == (3, 32, 48, 1) and np.load('r_$m/recon.npy').dtype == np.float32" "$m: recon.npy shape"
  check "abs(np.load('r_$m/recon.npy').max() * json.load(open('r_$m.json'))['output_scale'] - 1) < 1e-5" "$m: recon.npy unscaled"
done
# One unit: every method's arrays compare directly (A x = y, the PSF at sum 1): totals within 25%
# of FISTA's (measured 0.8-1%), the UDN's within 2x (60 steps leave it near its bright start:
# +51%); recon.json says the unit beside recon.npy. Every output holds run.json: the metrics'
# keys, the command, the options as given, the inputs' checksums.
for m in fista-avg admm wiener udn; do
  tol=0.25; [ $m = udn ] && tol=1
  check "abs(np.load('r_$m/recon.npy').sum() / np.load('r_fista/recon.npy').sum() - 1) < $tol" "$m: recon.npy not in FISTA's unit"
  check "'A x matches the measurements' in json.load(open('r_$m/recon.json'))['unit']" "$m: recon.json lacks the unit"
  check "(lambda j: j['command'][:2] == ['stinr', 'reconstruct'] and j['options_given']['method'] == '$m' and len(j['inputs']['psf']['fnv1a64']) == 16 and j['psnr_mean'] > 0 and j['stinr_version'])(json.load(open('r_$m/run.json')))" "$m: run.json"
done
# The history falls and carries PSNR with --gt: the first objective above the last.
check "(lambda a: a[0, 4] > a[-1, 4] and np.isfinite(a[:, 5]).all())(np.genfromtxt('r_fista/loss.csv', delimiter=',', skip_header=1))" "fista: loss.csv does not fall or lacks PSNR"
check "np.genfromtxt('r_wiener/loss.csv', delimiter=',', skip_header=1, ndmin=2).shape[0] == 1" "wiener: one history point"
# The INR: motion.npy, frames x H x W x 2 displacements (dx, dy) to frame 0, in place of the
# per-frame motion_*.npy (one copy of the field); eval reads either.
$R --method inr --preset tiny --iters 40 --save npy --out r_inr >/dev/null 2>err.txt || bad "inr: $(tail -1 err.txt)"
for f in recon.npy motion.npy loss.csv loss.png; do have r_inr/$f; done
[ ! -e r_inr/motion_0.npy ] && [ -z "$(ls r_inr | grep '^motion_')" ] && ok || bad "inr: motion_*.npy beside motion.npy"
check "np.load('r_inr/motion.npy').shape == (3, 32, 48, 2) and np.abs(np.load('r_inr/motion.npy')[0]).max() < 1e-3" "inr: motion.npy"
$S eval --gt sim/gt --rec r_inr --json >r_inr_eval.json 2>err.txt || bad "eval of --save npy: $(tail -1 err.txt)"
check "json.load(open('r_inr_eval.json'))['motion_pixels'] > 0" "eval: motion.npy not read"
check "len(np.genfromtxt('r_inr/loss.csv', delimiter=',', skip_header=1)) >= 10" "inr: loss history"
# With validation: every checked step's loss, the held-out loss where it validated (every 10th
# step here), the rendered residual at about 20 steps; empty cells, never NaN, elsewhere.
$R --method inr --preset tiny --iters 120 --holdout 0.2 --out r_hold >/dev/null 2>err.txt || bad "inr holdout: $(tail -1 err.txt)"
check "(lambda a: len(a) >= 20 and np.isfinite(a[:, 4]).all() and np.isfinite(a[:, 7]).sum() >= 10 and 10 <= np.isfinite(a[:, 3]).sum() < len(a))(np.genfromtxt('r_hold/loss.csv', delimiter=',', skip_header=1))" "inr: held-out loss in loss.csv"
! grep -qi "nan" r_hold/loss.csv && ok || bad "inr: NaN in loss.csv"
# Without --save npy no arrays are written.
$R --method fista --iters 5 --out r_plain >/dev/null 2>&1 && [ ! -e r_plain/recon.npy ] && [ -e r_plain/loss.csv ] && ok || bad "no --save: arrays written or no loss.csv"
$R --method fista --iters 5 --save png --out r_bad >/dev/null 2>err.txt; [ $? = 2 ] && grep -q "expected npy" err.txt && [ ! -e r_bad ] && ok || bad "--save png accepted"

# --video mp4|gif with ffmpeg; a clear message and nothing written without it.
if command -v ffmpeg >/dev/null; then
  $R --method fista --iters 5 --video gif --out v_gif >/dev/null 2>err.txt || bad "gif: $(tail -1 err.txt)"
  head -c 6 v_gif/recon.gif 2>/dev/null | grep -q "GIF89a" && ok || bad "recon.gif is not a GIF"
  $R --method fista --iters 5 --video mp4 --out v_mp4 >/dev/null 2>err.txt || bad "mp4: $(tail -1 err.txt)"
  head -c 12 v_mp4/recon.mp4 2>/dev/null | grep -q "ftyp" && ok || bad "recon.mp4 is not an MP4"
  # --fps sets the video's frame rate (ffprobe comes with ffmpeg).
  $R --method fista --iters 5 --video mp4 --fps 25 --out v_fps >/dev/null 2>err.txt || bad "--fps 25: $(tail -1 err.txt)"
  if command -v ffprobe >/dev/null; then
    rate=$(ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate -of csv=p=0 v_fps/recon.mp4)
    [ "$rate" = "25/1" ] && ok || bad "--fps 25 gave a frame rate of '$rate'"
    rate=$(ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate -of csv=p=0 v_mp4/recon.mp4)
    [ "$rate" = "10/1" ] && ok || bad "the default frame rate is '$rate', not 10/1"
  fi
else
  echo "note: no ffmpeg: checking the message only"
fi
PATH=/nonexistent $R --method fista --iters 5 --video mp4 --out v_none >/dev/null 2>err.txt
[ $? = 2 ] && grep -q "needs the ffmpeg program" err.txt && [ ! -e v_none ] && ok || bad "--video without ffmpeg: $(cat err.txt)"
$R --method fista --iters 5 --video avi --out v_bad >/dev/null 2>err.txt; [ $? = 2 ] && grep -q "expected mp4 or gif" err.txt && ok || bad "--video avi"

# Display: a gamma lifts the PNGs, a percentile clip raises the scale; recon.npy stays the data.
$R --method fista --iters 10 --save npy --display-gamma 2.2 --display-clip 99 --out d_lift --metrics-json d_lift.json >/dev/null 2>&1 || bad "display options"
cmp -s d_lift/frame_001.png r_fista/frame_001.png && bad "--display-gamma changed nothing" || ok
check "json.load(open('d_lift.json'))['output_scale'] > json.load(open('r_fista.json'))['output_scale']" "--display-clip 99 did not raise the scale"
$R --method fista --iters 10 --save npy --out d_ref >/dev/null 2>&1
check "np.array_equal(np.load('d_ref/recon.npy'), np.load('d_lift/recon.npy'))" "display options changed recon.npy"
$R --method fista --iters 5 --display-gamma 0 --out d_bad >/dev/null 2>err.txt; [ $? = 2 ] && grep -q "display-gamma 0" err.txt && ok || bad "--display-gamma 0"
$R --method fista --iters 5 --display-clip 101 --out d_bad >/dev/null 2>err.txt; [ $? = 2 ] && grep -q "display-clip 101" err.txt && ok || bad "--display-clip 101"

# Preprocessing. --flip both on PSF and data: the reconstruction of flipped data, flipped back,
# is the reconstruction (convolution commutes with the flip; FISTA-TV's boundaries nearly).
$R --method fista --iters 30 --save npy --flip both --out p_flip >/dev/null 2>err.txt || bad "--flip both: $(tail -1 err.txt)"
# On even sizes the PSF's centre pixel (H/2, W/2) moves by one under the flip: one pixel of shift.
check "(lambda a, b: np.corrcoef(a[:, 2:-2, 2:-2].ravel(), b[:, 2:-2, 2:-2].ravel())[0, 1] > 0.99)(np.roll(np.load('p_flip/recon.npy')[:, ::-1, ::-1], (1, 1), axis=(1, 2)), np.load('r_fista/recon.npy'))" "--flip both is not a flip"
for f in ud lr; do $R --method wiener --flip $f --out p_$f >/dev/null 2>&1 && ok || bad "--flip $f"; done
$R --method wiener --flip sideways --out p_bad >/dev/null 2>err.txt; [ $? = 2 ] && grep -q "flip 'sideways'" err.txt && ok || bad "--flip sideways"
# --bgr on mono data changes nothing; on colour data it reverses the channels.
$R --method wiener --bgr --save npy --out p_bgr >/dev/null 2>&1 || bad "--bgr"
check "np.array_equal(np.load('p_bgr/recon.npy'), np.load('r_wiener/recon.npy'))" "--bgr changed mono data"
$S simulate --scene duck --frames 2 --size 32 32 --photons 500 --channels 3 --seed 3 --out simc >/dev/null 2>&1 || bad "colour simulate"
$S reconstruct --psf simc/psf.png --meas simc/meas --method wiener --save npy --out c_rgb >/dev/null 2>&1 || bad "colour"
$S reconstruct --psf simc/psf.png --meas simc/meas --method wiener --save npy --bgr --out c_bgr >/dev/null 2>&1 || bad "colour --bgr"
check "np.allclose(np.load('c_bgr/recon.npy')[..., ::-1], np.load('c_rgb/recon.npy'), atol=1e-6)" "--bgr does not reverse the channels"
# --background: a dark frame subtracted from every frame (here the first measurement frame: frame 0 goes to 0).
first=$(ls sim/meas | head -1)
$R --method fista --iters 5 --save npy --background sim/meas/$first --out p_dark >/dev/null 2>err.txt
rc=$?
[ $rc = 0 ] && ok || bad "--background: exit $rc: $(tail -1 err.txt)"
check "np.load('p_dark/recon.npy')[1:].max() > 0" "--background: nothing left"
$R --method fista --iters 5 --background simc/psf.png --out p_dark2 >/dev/null 2>err.txt
[ $? = 2 ] && grep -q "the dark frame simc/psf.png" err.txt && [ ! -e p_dark2 ] && ok || bad "--background of the wrong size: $(cat err.txt)"
# --bg-region: the mean of a region subtracted; a region off the image is refused by name.
$R --method fista --iters 5 --bg-region 0 4 0 4 --out p_region >/dev/null 2>&1 && ok || bad "--bg-region"
$R --method fista --iters 5 --bg-region 0 40 0 4 --out p_region2 >/dev/null 2>err.txt
[ $? = 2 ] && grep -q "background region" err.txt && ok || bad "--bg-region off the image: $(cat err.txt)"
$R --method fista --iters 5 --bg-region 0 4 0 4 --bg corner --out p_region3 >/dev/null 2>err.txt
[ $? = 2 ] && grep -q "not both" err.txt && ok || bad "--bg-region with --bg"
# Any integer --downsample, and --psf-downsample.
$R --method wiener --downsample 3 --save npy --out p_ds3 >/dev/null 2>err.txt || bad "--downsample 3: $(tail -1 err.txt)"
check "np.load('p_ds3/recon.npy').shape == (3, 10, 16, 1)" "--downsample 3 shape"
$R --method wiener --psf-downsample 2 --out p_psfds >/dev/null 2>err.txt
[ $? = 2 ] && grep -q "psf-downsample" err.txt && ok || bad "--psf-downsample 2 on a same-size PSF: $(cat err.txt)"
# A PSF at twice the measurements' size: resized to them, with a note.
$S reconstruct --psf sim/psf.png --meas sim/meas --method wiener --downsample 2 --psf-downsample 1 --out p_big >/dev/null 2>err.txt
[ $? = 0 ] && grep -q "box-downsampled by 2 to match" err.txt && ok || bad "a PSF twice the size: $(cat err.txt)"
# Saturation warnings count the PSF's and the measurements' saturated values.
$S simulate --scene hand --frames 2 --size 32 32 --photons 300 --full-well 100 --seed 3 --out simsat >/dev/null 2>&1
$S reconstruct --psf simsat/psf.png --meas simsat/meas --method fista --iters 5 --out p_sat >/dev/null 2>err.txt
grep -q "measurement value(s) .* are saturated" err.txt && ok || bad "no saturation warning: $(cat err.txt)"
! grep -q "PSF value(s) are saturated" err.txt && ok || bad "a PSF scaled to its maximum reported as saturated"

echo "outputs: $pass passed, $fail failed"
[ $fail = 0 ]
