#!/usr/bin/env bash
# Shards (reconstruct --shard K/N) and stinr merge (docs/scale.md): the merged folder is
# cmp-identical to one run over every window (frames, motion, tracks, arrays, parameters); a
# shard killed after a checkpoint resumes to the same bits; a merge that cannot be right (a
# shard missing, given twice, from other inputs or options, a second merge at once) is refused
# by name and leaves OUT as it was.
#   shards.sh STINR TMPDIR
# Ends with "shards: N passed, N failed".
set -u
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

# same_run A B: every file of A is in B with the same bytes, but loss.csv's seconds column and
# run.json (times, the command lines, the shards' record).
same_run() {
  local d=""
  for f in "$1"/*; do
    b=$(basename "$f")
    case "$b" in
      run.json) continue ;;
      loss.csv) cmp -s <(cut -d, -f1,2,4- "$f") <(cut -d, -f1,2,4- "$2/$b") || d="$d $b" ;;
      *) cmp -s "$f" "$2/$b" || d="$d $b" ;;
    esac
  done
  [ -z "$d" ] && ok || bad "$3:$d differ"
}
snapshot() { (cd "$1" && find . -type f -exec md5sum {} + | sort) >"snap_$(basename "$1")"; }
unchanged() {
  if (cd "$1" && find . -type f -exec md5sum {} + | sort) | cmp -s - "snap_$(basename "$1")"; then ok; else bad "$2: $1 changed"; fi
}
expect_refusal() {  # PATTERN CMD...: exit 2 and PATTERN on stderr
  local pat=$1
  shift
  "$@" >out.txt 2>err.txt
  local rc=$?
  [ $rc = 2 ] && grep -Eq -- "$pat" err.txt && ok || bad "$* -> exit $rc: $(tail -1 err.txt) (expected '$pat')"
}

# A moving scene of 30 frames in windows of 8 (the default overlap: 2 frames): 5 windows.
$S simulate --scene hydra --frames 30 --size 32 32 --photons 20 --seed 4 --out sim >/dev/null 2>&1 || { echo "cannot simulate"; exit 1; }
$S simulate --scene hydra --frames 30 --size 32 32 --photons 20 --seed 5 --out other >/dev/null 2>&1
A="--psf sim/psf.png --meas sim/meas --method inr --preset tiny --iters 150 --warm-start 30 --window 8 --device cpu --save npy"
$S reconstruct $A --out whole >/dev/null 2>err.txt || bad "one run: $(tail -1 err.txt)"
grep -q '"batches": 5' whole/run.json && ok || bad "one run: not 5 windows"
for k in 0 1 2; do $S reconstruct $A --shard $k/3 --out part_$k >/dev/null 2>err.txt || bad "shard $k: $(tail -1 err.txt)"; done
$S merge joined part_2 part_0 part_1 >/dev/null 2>err.txt || bad "merge: $(tail -1 err.txt)"
same_run whole joined "merged against one run"
[ -f joined/recon.npy ] && [ -f joined/motion.npy ] && [ -f joined/trajectories.csv ] && ok || bad "merge: arrays or tracks missing"
# The space-time warm start solves each window's own frames: shards merge to the run's bits too.
B="--psf sim/psf.png --meas sim/meas --method inr --motion on --iters 150 --warm-start 30 --window 8 --warm-start-method fista-st --device cpu --save npy"
$S reconstruct $B --out whole_st >/dev/null 2>err.txt || bad "one run, space-time warm start: $(tail -1 err.txt)"
grep -q "warm start's frames by space-time TV" err.txt && ok || bad "the space-time warm start did not run"
for k in 0 1 2; do $S reconstruct $B --shard $k/3 --out st_$k >/dev/null 2>err.txt || bad "shard $k, space-time warm start: $(tail -1 err.txt)"; done
$S merge joined_st st_1 st_0 st_2 >/dev/null 2>err.txt || bad "merge, space-time warm start: $(tail -1 err.txt)"
same_run whole_st joined_st "space-time warm start: merged against one run"

# A shard killed after its second checkpoint resumes from it to the same shard folder.
{ (STINR_TEST_KILL_AFTER_CHECKPOINT=2 exec $S reconstruct $A --shard 2/3 --out killed --checkpoint-every 40 >/dev/null 2>&1); } 2>/dev/null
[ -d killed.checkpoint ] && [ ! -e killed/shard.json ] && ok || bad "kill: no checkpoint left, or the shard finished"
$S reconstruct --resume killed >/dev/null 2>err.txt || bad "resume: $(tail -1 err.txt)"
for f in part_2/window_*.npy part_2/parameters.f32; do cmp -s "$f" "killed/$(basename "$f")" || bad "resume: $(basename "$f") differs"; done
[ ! -e killed.checkpoint ] && ok || bad "resume: checkpoint left behind"
$S merge joined2 part_0 part_1 killed >/dev/null 2>err.txt || bad "merge with the resumed shard: $(tail -1 err.txt)"
same_run whole joined2 "merged with a resumed shard"

# Given the video's summary (--check-only --summary-out), each shard reads only its frames: the
# same bits. A summary of other data, other preprocessing or other options is refused.
$S reconstruct $A --shard 0/3 --out x --check-only --summary-out summary.json >/dev/null 2>err.txt || bad "summary: $(tail -1 err.txt)"
[ ! -e x ] && ok || bad "--check-only wrote its --out"
for k in 0 1 2; do $S reconstruct $A --shard $k/3 --summary summary.json --out light_$k >/dev/null 2>err.txt || bad "shard $k with the summary: $(tail -1 err.txt)"; done
$S merge joined_light light_0 light_1 light_2 >/dev/null 2>err.txt || bad "merge of summary shards: $(tail -1 err.txt)"
same_run whole joined_light "shards that read only their frames"
expect_refusal "frame [0-9]+ of --meas other/meas is not the one it was made from" $S reconstruct ${A/sim\/meas/other\/meas} --shard 1/3 --summary summary.json --out bad
expect_refusal "is not the one it was made from" $S reconstruct $A --bg 5 --shard 1/3 --summary summary.json --out bad
expect_refusal "made with the options" $S reconstruct ${A/--iters 150/--iters 160} --shard 1/3 --summary summary.json --out bad
expect_refusal "goes with --shard" $S reconstruct $A --summary summary.json --out bad
expect_refusal "goes with --check-only" $S reconstruct $A --summary-out s2.json --out bad
[ ! -e bad ] && [ ! -e s2.json ] && ok || bad "a refused summary run left files"
# An edited summary is refused by every task that reads it (each reads the same file, so merge
# could not tell): by its checksum, and behind it (sealed again) by each value's range.
/usr/bin/python3 -c "
t = open('summary.json').read(); open('edited.json', 'w').write(t.replace('\"holdout\": \"', '\"holdout\": \"-', 1))"
expect_refusal "edited.json: its contents do not match their checksum" $S reconstruct $A --shard 1/3 --summary edited.json --out bad
for edit in "ymax=-0x1p+0" "holdout=0x1.ccccccccccccdp-1" "noise_floor=-0x1p+0" "saturated=-0x1.4p+2" "zero_residual=-0x1p+0"; do
  cp summary.json edited.json && edit_json edited.json "j['${edit%%=*}'] = '${edit#*=}'"
  expect_refusal "edited.json: ${edit%%=*} is" $S reconstruct $A --shard 1/3 --summary edited.json --out bad
done
cp summary.json edited.json && edit_json edited.json "j['ymax'] = j['ymax']"
$S reconstruct $A --shard 1/3 --summary edited.json --out resealed >/dev/null 2>err.txt && ok || bad "a summary sealed again unchanged: $(tail -1 err.txt)"
expect_refusal "not a shard of light_0's run: its summary file" $S merge joined_light light_0 resealed light_2 --force
# A summary made with another PSF than the shard's is refused before any data is read.
expect_refusal "summary.json: made from another --psf file than other/psf.png" $S reconstruct ${A/sim\/psf.png/other\/psf.png} --shard 1/3 --summary summary.json --out bad
# The plan inside a summary (--preset auto) is range-checked field by field behind the seal.
$S reconstruct ${A/--preset tiny/--preset auto --motion on} --shard 0/3 --check-only --summary-out sauto.json --out x >/dev/null 2>err.txt || bad "auto summary: $(tail -1 err.txt)"
for edit in "motion_prior=-0x1p+10" "frames_per_step=0x1.e848p+19" "holdout=0x1.4p+2" "inr_tv=0x1p+200" "warm_start_tv=-0x1p+0"; do
  cp sauto.json edited.json && edit_json edited.json "j['plan']['${edit%%=*}'] = '${edit#*=}'"
  expect_refusal "edited.json: plan: ${edit%%=*} is" $S reconstruct ${A/--preset tiny/--preset auto --motion on} --shard 1/3 --summary edited.json --out bad
done
cp summary.json edited.json && edit_json edited.json "j['saturated'] = '0x1p-1'"
expect_refusal "edited.json: saturated is not a whole count" $S reconstruct $A --shard 1/3 --summary edited.json --out bad
[ ! -e bad ] && ok || bad "a refused summary left files"

# Refusals, each naming the shard, with OUT (an earlier merge) untouched.
snapshot joined
expect_refusal "shard 1/3 is missing" $S merge joined part_0 part_2 --force
unchanged joined "a shard missing"
expect_refusal "shard 0/3 is given twice: part_0 and part_0" $S merge joined part_0 part_0 part_1 part_2 --force
$S reconstruct ${A/sim\/meas/other\/meas} --shard 1/3 --out foreign >/dev/null 2>&1
expect_refusal "foreign: not a shard of part_0's run: its meas file" $S merge joined part_0 foreign part_2 --force
unchanged joined "a shard of other inputs"
$S reconstruct ${A/--iters 150/--iters 160} --shard 1/3 --out other_opts >/dev/null 2>&1
expect_refusal "other_opts: not a shard of part_0's run: its options" $S merge joined part_0 other_opts part_2 --force
expect_refusal "not a shard folder" $S merge joined part_0 sim part_2 --force
# A damaged shard.json is refused by name, never read past what it claims: an edit by its
# checksum, and behind it (an edit sealed again) every value by its range.
cp -r part_1 damaged && /usr/bin/python3 -c "
import json
j = json.load(open('damaged/shard.json')); j['frames'] = 1000000000
json.dump(j, open('damaged/shard.json', 'w'), indent=2)"
expect_refusal "damaged/shard.json: has no checksum" $S merge joined part_0 damaged part_2 --force
cp part_1/shard.json damaged/ && /usr/bin/python3 -c "
p = 'damaged/shard.json'; t = open(p).read(); i = t.index('\"frames\": ') + 10; open(p, 'w').write(t[:i] + '9' + t[i:])"
expect_refusal "damaged/shard.json: its contents do not match their checksum" $S merge joined part_0 damaged part_2 --force
cp part_1/shard.json damaged/ && edit_json damaged/shard.json "j['frames'] = 1000000000; j['window'] = 1; j['overlap'] = 0"
expect_refusal "damaged/shard.json: frames and window give" $S merge joined part_0 damaged part_2 --force
for edit in "measurement_max=-0x1p+0" "measurement_max=0x1p+100" "zero_residual=-0x1p+0"; do
  cp part_1/shard.json damaged/ && edit_json damaged/shard.json "j['${edit%%=*}'] = '${edit#*=}'"
  expect_refusal "damaged/shard.json: ${edit%%=*} is" $S merge joined part_0 damaged part_2 --force
done
for edit in "display_gamma=0" "display_gamma=-1" "display_clip=500" "fps=0"; do
  cp part_1/shard.json damaged/ && edit_json damaged/shard.json "j['record']['files']['${edit%%=*}'] = ${edit#*=}"
  expect_refusal "record.files: ${edit%%=*} is not a number in" $S merge joined part_0 damaged part_2 --force
done
# Window arrays are checked against their checksums: zeroed, frames reversed, another window's.
cp part_1/shard.json damaged/
for w in damaged/window_*.npy; do
  cp "$w" keep.npy
  /usr/bin/python3 -c "import numpy as n, sys; a = n.load('keep.npy'); n.save('$w', n.zeros_like(a))"
  expect_refusal "$w: its bytes are not the ones its shard wrote" $S merge joined part_0 damaged part_2 --force
  /usr/bin/python3 -c "import numpy as n, sys; a = n.load('keep.npy'); n.save('$w', n.ascontiguousarray(a[::-1]))"
  expect_refusal "$w: its bytes are not the ones its shard wrote" $S merge joined part_0 damaged part_2 --force
  cp keep.npy "$w"
done
# parameters.f32 is merged only as its shard wrote it: a link, or other bytes, are refused.
mv damaged/parameters.f32 keep.f32 && ln -s /etc/passwd damaged/parameters.f32
expect_refusal "damaged/parameters.f32: is a symbolic link" $S merge joined part_0 damaged part_2 --force
rm damaged/parameters.f32 && head -c 4000 /dev/urandom >damaged/parameters.f32
expect_refusal "damaged/parameters.f32: its bytes are not the ones its shard wrote" $S merge joined part_0 damaged part_2 --force
mv -f keep.f32 damaged/parameters.f32
# Behind the seal (sealed again after the edit), every value merge uses is range-checked.
for edit in "seconds=-1e300" "seconds='abc'" "ceiling_fraction=-7" "history=5" "history=[['a']*8]" "plan=5"; do
  cp part_1/shard.json damaged/ && edit_json damaged/shard.json "j['${edit%%=*}'] = ${edit#*=}"
  expect_refusal "damaged/shard.json: ${edit%%=*} " $S merge joined part_0 damaged part_2 --force
done
cp part_1/shard.json damaged/ && edit_json damaged/shard.json "j['windows'][0]['frame_residuals'][0] = '-0x1p+0'"
expect_refusal "damaged/shard.json: frame_residuals of window 1 holds a negative residual" $S merge joined part_0 damaged part_2 --force
# A window array of values no reconstruction holds, its checksum forged to match: refused.
cp part_1/shard.json damaged/ && cp damaged/window_0001.npy keep.npy
/usr/bin/python3 -c "import numpy as n; a = n.load('keep.npy'); a[:] = -1e30 * 10; n.save('damaged/window_0001.npy', a)"
edit_json damaged/shard.json "import zlib; j['windows'][0]['crc32'] = '%08x' % zlib.crc32(open('damaged/window_0001.npy', 'rb').read())"
expect_refusal "damaged/window_0001.npy: value 0 is .*, not a finite value a reconstruction holds" $S merge joined part_0 damaged part_2 --force
cp keep.npy damaged/window_0001.npy && cp part_1/shard.json damaged/
# Values in range each, whose product is not: windows near 1e30 at a scale near 1e30 give inf,
# refused after the join (found in review, 2026-12-25); counts that would overflow a run's.
for d in damaged part_0 part_2; do cp -r $d ${d}_big; done
for d in damaged_big part_0_big part_2_big; do
  for w in $d/window_????.npy; do
    /usr/bin/python3 -c "import numpy as n; a = n.load('$w'); n.save('$w', (n.abs(a) + 1).astype(n.float32) * n.float32(1e29))"
  done
  edit_json $d/shard.json "import zlib, os
for w in j['windows']:
    f = '$d/window_%04d.npy' % w['index']; w['crc32'] = '%08x' % zlib.crc32(open(f, 'rb').read())
    m = '$d/window_%04d_motion.npy' % w['index']
    if os.path.exists(m): w['motion_crc32'] = '%08x' % zlib.crc32(open(m, 'rb').read())
j['measurement_max'] = '0x1.8p+99'"
done
expect_refusal "give values beyond float32: damaged shard files; nothing was written" $S merge joined part_0_big damaged_big part_2_big --force
rm -rf damaged_big part_0_big part_2_big
cp part_1/shard.json damaged/ && edit_json damaged/shard.json "j['steps'] = 3000000000"
expect_refusal "damaged/shard.json: steps is not a whole number in \[0, 1000000000\]" $S merge joined part_0 damaged part_2 --force
cp part_1/shard.json damaged/ && edit_json damaged/shard.json "j['history'][0] = [1e18, 1e18, 1e300, 1e308, -1e308, -1e308, 1e308, -1e308]"
expect_refusal "damaged/shard.json: history holds a point out of range" $S merge joined part_0 damaged part_2 --force
cp part_1/shard.json damaged/ && mv damaged/shard.json damaged.json && ln -s ../damaged.json damaged/shard.json
expect_refusal "damaged/shard.json: is a symbolic link" $S merge joined part_0 damaged part_2 --force
rm damaged/shard.json && mkfifo damaged/shard.json
expect_refusal "damaged/shard.json: is a FIFO" timeout 20 $S merge joined part_0 damaged part_2 --force
rm damaged/shard.json && cp part_1/shard.json damaged/
ws=(damaged/window_*.npy)
if [ ${#ws[@]} -ge 2 ]; then
  cp "${ws[0]}" keep.npy && cp "${ws[1]}" "${ws[0]}"
  expect_refusal "${ws[0]}: its bytes are not the ones its shard wrote" $S merge joined part_0 damaged part_2 --force
  cp keep.npy "${ws[0]}"
fi
head -c 300 part_1/shard.json >damaged/shard.json
expect_refusal "damaged/shard.json" $S merge joined part_0 damaged part_2 --force
cp part_1/shard.json damaged/ && rm -f damaged/window_0002.npy
expect_refusal "window_0002.npy, which its shard.json lists .window 2.s frames., is missing" $S merge joined part_0 damaged part_2 --force
unchanged joined "damaged shards"
# The run's own inputs are never merge's OUT, even with --force, from any folder (fixed 2026-12-25).
snapshot sim
expect_refusal "OUT sim: holds the input sim/psf.png; choose another output" $S merge sim part_0 part_1 part_2 --force
expect_refusal "OUT sim/meas: is the input sim/meas" $S merge sim/meas part_0 part_1 part_2 --force
mkdir -p elsewhere && cd elsewhere
expect_refusal "OUT ../sim: holds the input" $S merge ../sim ../part_0 ../part_1 ../part_2 --force
cd ..
unchanged sim "merge --force over the dataset"
expect_refusal "expected K/N" $S reconstruct $A --shard 3/3 --out bad
expect_refusal "at most 5 shards" $S reconstruct $A --shard 0/6 --out bad
expect_refusal "only the INR is sharded" $S reconstruct --psf sim/psf.png --meas sim/meas --method fista --shard 0/2 --out bad
expect_refusal "overlap 5: must be in .0, 4. \(half a window\)" $S reconstruct $A --overlap 5 --out bad
[ ! -e bad ] && ok || bad "a refused shard left its folder"
# Two merges into one OUT at once: the second is refused, the first completes.
(STINR_TEST_MERGE_PAUSE=3000 exec $S merge twice part_0 part_1 part_2 >/dev/null 2>first_err.txt) &
first=$!
sleep 1
expect_refusal "another stinr run is writing it" $S merge twice part_0 part_1 part_2
wait $first && ok || bad "the first merge: $(tail -1 first_err.txt)"
same_run whole twice "the first of two merges"

# A video file as the measurements: each shard decodes only its own frames (ffmpeg's select),
# which the summary's frame checksums confirm, and the merge is the whole run's.
if command -v ffmpeg >/dev/null; then
  ffmpeg -v error -y -framerate 10 -i sim/meas/frame_%03d.png -c:v ffv1 meas.mkv
  V=${A/sim\/meas/meas.mkv}
  $S reconstruct $V --out vwhole >/dev/null 2>err.txt || bad "the video whole: $(tail -1 err.txt)"
  $S reconstruct $V --shard 0/3 --check-only --summary-out vsum.json --out x >/dev/null 2>err.txt || bad "video summary: $(tail -1 err.txt)"
  for k in 0 1 2; do
    $S reconstruct $V --shard $k/3 --summary vsum.json --out vpart_$k >/dev/null 2>err.txt || bad "video shard $k: $(tail -1 err.txt)"
  done
  $S merge vjoined vpart_0 vpart_1 vpart_2 >/dev/null 2>err.txt || bad "video merge: $(tail -1 err.txt)"
  same_run vwhole vjoined "the video's shards"
else
  echo "shards: ffmpeg not installed, the video case skipped"
fi

echo "shards: $pass passed, $fail failed"
[ $fail = 0 ]
