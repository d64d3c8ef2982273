#!/usr/bin/env bash
# What a user's mistakes and accidents get (issue 9, docs/robustness.md): each case runs stinr
# as a user would and checks the exit code, the message and that nothing was destroyed.
#   robustness.sh STINR TMPDIR
# Ends with "N passed, N failed".
set -u
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

# expect RC PATTERN CMD...: exit code RC and stderr matching PATTERN (grep -E).
expect() {
  local rc=$1 pat=$2
  shift 2
  "$@" >"$T/out.txt" 2>"$T/err.txt"
  local got=$?
  if [ "$got" != "$rc" ]; then bad "$* -> exit $got, expected $rc: $(tail -2 "$T/err.txt")"; return; fi
  if [ -n "$pat" ] && ! grep -Eq -- "$pat" "$T/err.txt"; then bad "$* -> stderr lacks '$pat': $(tail -2 "$T/err.txt")"; return; fi
  if grep -Eiq '(^|[^a-z_])(nan|inf)([^a-z_]|$)' "$T/out.txt"; then bad "$* -> NaN/Inf in stdout"; return; fi
  ok
}
# identical A B: the same bytes; loss.csv the same but for its seconds column (wall time);
# run.json the same but for its times, its peak memory and the command line (a resume's says --resume).
identical() {
  case "$(basename "$1")" in
    loss.csv) cmp -s <(cut -d, -f1,2,4- "$1") <(cut -d, -f1,2,4- "$2") ;;
    run.json) /usr/bin/python3 -c "import json, sys
kept = lambda f: {k: v for k, v in json.load(open(f)).items() if not k.startswith('seconds') and k not in ('command', 'peak_memory_mib')}
sys.exit(0 if kept(sys.argv[1]) == kept(sys.argv[2]) else 1)" "$1" "$2" ;;
    *) cmp -s "$1" "$2" ;;
  esac
}
# same DIR: the listing and contents of DIR are what they were (saved by snapshot DIR).
snapshot() { (cd "$1" && find . -type f -exec md5sum {} + | sort) >"$T/snap_$(basename "$1")"; }
same() {
  if (cd "$1" && find . -type f -exec md5sum {} + | sort) | cmp -s - "$T/snap_$(basename "$1")"; then ok; else bad "$1 changed"; fi
}

$S simulate --scene hydra --frames 4 --size 24 32 --photons 200 --seed 3 --out sim >/dev/null 2>&1 || { echo "cannot simulate"; exit 1; }
R="reconstruct --psf sim/psf.png --meas sim/meas"
snapshot sim

# 1. --out never destroys anything.
mkdir -p work && cp -r sim work/ && snapshot work
cd work && expect 2 "current folder" "$S" $R --method fista --iters 3 --out . ; cd "$T"; same work
cd work/sim && expect 2 "current folder or a folder above" "$S" reconstruct --psf psf.png --meas meas --method fista --iters 3 --out .. ; cd "$T"; same work
expect 2 "is the input" $S $R --method fista --iters 3 --out sim/meas; same sim
expect 2 "is the input" $S $R --method fista --iters 3 --out sim/meas/; same sim
expect 2 "holds the input" $S $R --method fista --iters 3 --out sim; same sim
expect 2 "holds the input" $S $R --method fista --iters 3 --out sim --force; same sim
echo keep >afile
expect 2 "is a file, not a folder" $S $R --method fista --iters 3 --out afile
[ "$(cat afile)" = keep ] && ok || bad "afile replaced"
mkdir -p mine && echo precious >mine/notes.txt
expect 2 "did not make and is not empty" $S $R --method fista --iters 3 --out mine
[ "$(cat mine/notes.txt)" = precious ] && ok || bad "mine/ emptied"
expect 0 "" $S $R --method fista --iters 3 --out mine --force
[ -f mine/frame_000.png ] && [ ! -e mine/notes.txt ] && ok || bad "--force did not replace mine/"
expect 0 "" $S $R --method fista --iters 3 --out rec/      # trailing slash
[ -f rec/frame_003.png ] && [ -f rec/.stinr-output ] && ok || bad "rec/ not written"
expect 0 "" $S $R --method fista --iters 4 --out rec        # a folder stinr made is replaced
ls | grep -q 'stinr-new\|stinr-old' && bad "temporary folders left behind" || ok
# 2. Single files: never over a link, FIFO or device; nothing left behind.
ln -s afile link.json
expect 2 "symbolic link" $S $R --method fista --iters 3 --out rec2 --metrics-json link.json
[ -L link.json ] && [ "$(cat afile)" = keep ] && [ ! -e rec2 ] && ok || bad "link replaced or output written"
mkfifo fifo.json
expect 2 "FIFO" $S $R --method fista --iters 3 --out rec2 --metrics-json fifo.json
[ -p fifo.json ] && ok || bad "FIFO replaced"
expect 2 "device" $S $R --method fista --iters 3 --out rec2 --metrics-json /dev/full
[ -c /dev/full ] && ok || bad "/dev/full replaced"
expect 2 "symbolic link" $S montage --out link.json sim/gt/frame_000.png
# 3. Output paths are checked before the work.
expect 2 "does not exist" $S $R --method inr --preset tiny --iters 50 --out rec3 --metrics-json nodir/m.json
[ ! -e rec3 ] && ok || bad "rec3 written before the metrics path was refused"
ls *.part *.part-* 2>/dev/null && bad ".part files left" || ok
# Temporaries are created exclusively (fixed 2026-12-25): a user's m.json.part, or a link there, is not
# touched; a link at this process's own temporary name (exec keeps the shell's PID) is refused,
# its target unchanged.
echo keep >victim2
ln -s victim2 m2.json.part
$S $R --method fista --iters 3 --out rec_t --metrics-json m2.json >/dev/null 2>&1 &&
  [ -L m2.json.part ] && [ "$(cat victim2)" = keep ] && grep -q made_by m2.json && ok || bad "m2.json.part followed or m2.json not written"
expect 2 "m3.json.part-[0-9]+, the name of its temporary, is already there" \
  sh -c 'ln -s victim2 m3.json.part-$$ && exec "$@"' sh $S $R --method fista --iters 3 --out rec_t --force --metrics-json m3.json
[ "$(cat victim2)" = keep ] && [ ! -e m3.json ] && ok || bad "a link at the temporary's name was followed"
rm -f m3.json.part-* m2.json.part
# Exit codes (fixed 2026-12-25): standard output to a full disk is a failed write (5), a pipe its reader
# closed is not; a corrupt PNG's damage is named (2, no library's internal text); --metrics-json
# OUT is refused before any work; --resume DIR/ is DIR; SIGHUP stops a run as SIGTERM does.
$S plan --psf sim/psf.png --meas sim/meas --json >/dev/full 2>err_x.txt; rc=$?
[ $rc = 5 ] && grep -q "writing to standard output failed" err_x.txt && ok || bad "plan --json >/dev/full: exit $rc"
$S eval --gt sim/gt --rec sim/gt --json >/dev/full 2>/dev/null; rc=$?
[ $rc = 5 ] && ok || bad "eval --json >/dev/full: exit $rc"
$S --version >/dev/full 2>/dev/null; rc=$?
[ $rc = 5 ] && ok || bad "--version >/dev/full: exit $rc"
$S reconstruct --help >/dev/full 2>/dev/null; rc=$?
[ $rc = 5 ] && ok || bad "reconstruct --help >/dev/full: exit $rc"
# A temporary's name taken is refused before the work (the run's PID is the shell's: exec).
expect 2 "--metrics-json m4.json: m4.json.part-[0-9]+, the name of its temporary, is already there" \
  sh -c 'ln -s victim2 m4.json.part-$$ && exec "$@"' sh $S $R --method fista --iters 3 --out rec_t4 --metrics-json m4.json
[ ! -e rec_t4 ] && ok || bad "a taken temporary name was found only after the work"
rm -f m4.json.part-*
$S plan --psf sim/psf.png --meas sim/meas --json 2>/dev/null | head -c 1 >/dev/null
[ "${PIPESTATUS[0]}" = 0 ] && ok || bad "plan --json | head: exit ${PIPESTATUS[0]}"
/usr/bin/python3 -c "
import struct, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
open('corrupt.png', 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 4, 4, 8, 0, 0, 0, 0))
    + chunk(b'IDAT', b'\x78\x9c' + b'\xff' * 30) + chunk(b'IEND', b''))"
expect 2 "corrupt.png: corrupt PNG \(damaged data\)" $S eval --gt corrupt.png --rec corrupt.png
expect 2 "--metrics-json mo: is --out mo itself; choose another name \(nothing was run\)" $S $R --method fista --iters 3 --out mo --metrics-json mo
expect 2 "is where stinr keeps --out's checkpoint" $S $R --method fista --iters 3 --out mo --metrics-json mo.checkpoint
[ ! -e mo ] && ok || bad "--metrics-json OUT: mo written"
{ (STINR_TEST_KILL_AFTER_CHECKPOINT=1 exec $S $R --method inr --preset tiny --iters 300 --checkpoint-every 20 --device cpu --out rs >/dev/null 2>&1); } 2>/dev/null
expect 0 "" $S reconstruct --resume rs/
[ -f rs/frame_000.png ] && [ ! -e rs.checkpoint ] && ok || bad "--resume rs/ did not finish rs"
$S $R --method fista --iters 1000000 --window 1 --device cpu --out hup >/dev/null 2>err_h.txt &
pid=$!
for _ in $(seq 1 600); do grep -q "it [0-9]*/1000000" err_h.txt 2>/dev/null && break; sleep 0.05; done
kill -HUP $pid; wait $pid; rc=$?
[ $rc = 130 ] && grep -q "interrupted" err_h.txt && [ -f hup/.stinr-output ] && [ ! -e hup.lock ] && ok || bad "SIGHUP: exit $rc: $(tail -1 err_h.txt)"

# Found by the adversarial pass (2026-12-25), fixed since:
# A video's size and frame count are known before it is decoded: a 130 KB FFV1 file of 400
# frames of 1024x1024 is refused for its size against the PSF from its first frame, under an
# address-space limit far below what decoding it whole takes; where the size fits, the memory
# it would take is said before ffmpeg starts.
if command -v ffmpeg >/dev/null; then
  ffmpeg -v error -y -f lavfi -i "nullsrc=s=1024x1024:d=40:r=10,format=gray" -c:v ffv1 big.mkv
  expect 2 "PSF sim/psf.png is 24x32 but measurement big.mkv is 1024x1024" sh -c 'ulimit -v 1500000 && exec "$@"' sh \
    $S plan --psf sim/psf.png --meas big.mkv
  /usr/bin/python3 -c "import numpy as n; a = n.zeros((1024, 1024), n.float32); a[500:503, 500:503] = 1; n.save('psf1k.npy', a)"
  expect 2 "big.mkv: 400 frame\(s\) of 1024x1024x1 \(gray\) need about [0-9.]+ GiB of memory to read" \
    sh -c 'ulimit -v 2500000 && exec "$@"' sh $S plan --psf psf1k.npy --meas big.mkv
  rm -f big.mkv psf1k.npy
else
  echo "robustness: ffmpeg not installed, the video cases skipped"
fi
# A PNG whose chunk fails its CRC (one byte changed after writing) is named, not decoded.
cp sim/gt/frame_000.png crc.png && /usr/bin/python3 -c "
b = bytearray(open('crc.png', 'rb').read()); i = b.index(b'IDAT') + 8; b[i] ^= 0x01; open('crc.png', 'wb').write(b)"
expect 2 "crc.png: corrupt PNG \(chunk 'IDAT' at byte [0-9]+ fails its CRC-32 check" $S eval --gt crc.png --rec sim/gt/frame_000.png
expect 2 "--bg '': expected none, corner or a non-negative number" $S $R --method fista --iters 3 --out bgx --bg ""
[ ! -e bgx ] && ok || bad "--bg '': bgx written"
# A signal in a run's first instant (sent before exec, pending with the signal blocked: the
# earliest one can come): reconstruct exits 130 with nothing written and no lock; another
# command ends by it, as by any signal.
cat >first_signal.py <<'PY'
import os, signal, sys
signal.pthread_sigmask(signal.SIG_BLOCK, {int(sys.argv[1])})
os.kill(os.getpid(), int(sys.argv[1]))
os.execv(sys.argv[2], sys.argv[2:])
PY
for sig in 15 1 2; do
  expect 130 "interrupted before the run started; nothing was written" /usr/bin/python3 first_signal.py $sig $S $R --method fista --iters 3 --out early
  [ ! -e early ] && [ ! -e early.lock ] && ! ls early.* >/dev/null 2>&1 && ok || bad "signal $sig in the first instant left: $(ls -d early* 2>&1)"
done
/usr/bin/python3 first_signal.py 15 $S plan --psf sim/psf.png --meas sim/meas >/dev/null 2>&1; rc=$?
[ $rc = 143 ] && ok || bad "plan with SIGTERM in its first instant: exit $rc"
# Signals at any moment of a short run: it finishes (0) or stops (130, or 143 before exec), and
# never leaves its lock or a temporary.
for ms in 1 3 6 10 20 40 80; do
  $S $R --method fista --iters 3 --device cpu --out tick --force >/dev/null 2>&1 &
  pid=$!
  sleep "$(printf '0.%03d' "$ms")"
  kill -TERM $pid 2>/dev/null; wait $pid; rc=$?
  case $rc in 0|130|143) ok ;; *) bad "SIGTERM after ${ms} ms: exit $rc" ;; esac
  [ ! -e tick.lock ] && ! ls tick.stinr-* tick.part-* >/dev/null 2>&1 && ok || bad "SIGTERM after ${ms} ms left: $(ls -d tick.* 2>&1)"
done
# A signal ignored when stinr starts stays ignored (nohup's SIGHUP, a trap '' INT): the run goes
# on; SIGTERM then stops it as usual.
nohup $S $R --method fista --iters 1000000 --window 1 --device cpu --out nh >/dev/null 2>err_nh.txt &
pid=$!
for _ in $(seq 1 600); do grep -q "it [0-9]*/1000000" err_nh.txt 2>/dev/null && break; sleep 0.05; done
kill -HUP $pid; sleep 0.5
kill -0 $pid 2>/dev/null && ok || bad "nohup: SIGHUP stopped the run: $(tail -1 err_nh.txt)"
kill -TERM $pid; wait $pid; rc=$?
[ $rc = 130 ] && ok || bad "nohup then SIGTERM: exit $rc"
# A video whose frames are not what its container lists: a damaged frame (ffmpeg skips it) or a
# frame of another size (ffmpeg would rescale it) is refused, not read as other frames.
if command -v ffmpeg >/dev/null; then
  ffmpeg -v error -y -framerate 10 -i sim/meas/frame_%03d.png -c:v copy png4.mkv
  /usr/bin/python3 -c "
d = bytearray(open('png4.mkv', 'rb').read()); i = [k for k in range(len(d)) if d[k:k + 4] == b'IDAT'][2]
d[i + 20] ^= 0xff; open('png4_bad.mkv', 'wb').write(d)"
  expect 2 "png4_bad.mkv: decoding gave the bytes of 3 frame\(s\) of 24x32, where its container lists 4" \
    $S reconstruct --psf sim/psf.png --meas png4_bad.mkv --method fista --iters 3 --out vbad
  mkdir -p vsz && cp sim/meas/frame_00[0-2].png vsz/ && ffmpeg -v error -y -i sim/meas/frame_003.png -vf scale=64:48 vsz/frame_003.png
  ffmpeg -v error -y -framerate 10 -i vsz/frame_%03d.png -c:v copy vsz.mkv
  expect 2 "vsz.mkv: frame 3 is 48x64, not 24x32 as its first" \
    $S reconstruct --psf sim/psf.png --meas vsz.mkv --method fista --iters 3 --out vbad
  # The same number of pixels in another shape (a frame turned by 90 degrees) is named too.
  mkdir -p vtr && cp sim/meas/frame_00[0-2].png vtr/ && ffmpeg -v error -y -i sim/meas/frame_003.png -vf transpose=1 vtr/frame_003.png
  ffmpeg -v error -y -framerate 10 -i vtr/frame_%03d.png -c:v copy vtr.nut
  expect 2 "vtr.nut: frame 3 is 32x24, not 24x32 as its first" $S reconstruct --psf sim/psf.png --meas vtr.nut --method fista --iters 3 --out vbad
  [ ! -e vbad ] && ok || bad "a damaged video: vbad written"
fi
head -c "$(( $(stat -c %s sim/gt/frame_000.png) - 12 ))" sim/gt/frame_000.png >noiend.png
expect 2 "noiend.png: corrupt PNG \(no IEND chunk: the file is cut short\)" $S eval --gt noiend.png --rec sim/gt/frame_000.png
# A deleted current folder: named as such (2), never an internal error.
mkdir gone && (cd gone && rmdir ../gone && expect 2 "the current folder no longer exists" \
  $S reconstruct --psf "$T/sim/psf.png" --meas "$T/sim/meas" --method fista --iters 3 --out "$T/from_gone"; echo "$pass $fail" >"$T/gone.txt")
read -r pass fail <gone.txt
[ ! -e from_gone ] && ok || bad "from a deleted folder: from_gone written"

# 3b. One output policy (issue 24): replaced without --force only when stinr wrote it, as the
# same kind of output, and nobody added files; never inside an input folder; the checkpoint
# folder too; an interrupted rerun keeps the finished output.
mkdir o1.checkpoint && echo precious >o1.checkpoint/thesis.txt
expect 2 "o1.checkpoint: is a folder stinr did not make .*pass --force" $S $R --method inr --preset tiny --iters 20 --checkpoint-every 0 --out o1
[ "$(cat o1.checkpoint/thesis.txt)" = precious ] && [ ! -e o1 ] && ok || bad "o1.checkpoint emptied or o1 written"
echo precious >o2.checkpoint
expect 2 "o2.checkpoint: exists and is not a folder" $S $R --method inr --preset tiny --iters 20 --out o2 --force
[ "$(cat o2.checkpoint)" = precious ] && ok || bad "o2.checkpoint replaced"
$S $R --method inr --preset tiny --iters 5000 --checkpoint-every 10 --device cpu --out o3 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do [ -f o3.checkpoint/checkpoint.bin ] && break; sleep 0.05; done
kill -9 $pid; wait $pid 2>/dev/null
# A temporary the kill could have left mid-write (its PID gone): a refused run keeps it too.
sh -c 'exit 0' & dead=$!; wait $dead
echo partial >o3.checkpoint/checkpoint.bin.part-$dead
snapshot o3.checkpoint
expect 2 "o3.checkpoint: holds the checkpoint of an earlier run \(step [0-9]+\); continue it with: stinr reconstruct --resume o3" \
  $S $R --method inr --preset tiny --iters 20 --out o3
same o3.checkpoint
expect 0 "" $S $R --method inr --preset tiny --iters 20 --out o3 --force
[ -f o3/frame_000.png ] && [ ! -e o3.checkpoint ] && ok || bad "--force did not discard the old checkpoint"
# A checkpoint of an earlier stinr's format (5: state.txt, args.txt, arrays.f32) is neither
# resumed into garbage nor discarded silently.
mkdir o5.checkpoint && echo '{"made_by": "stinr reconstruct checkpoint"}' >o5.checkpoint/.stinr-output
echo "version 5" >o5.checkpoint/state.txt && echo reconstruct >o5.checkpoint/args.txt
expect 2 "o5.checkpoint holds a checkpoint in the format of an earlier stinr \(5\)" $S reconstruct --resume o5
expect 2 "o5.checkpoint: holds the checkpoint of an earlier run, in the format of an earlier stinr \(5\)" \
  $S $R --method inr --preset tiny --iters 5 --out o5
[ -f o5.checkpoint/state.txt ] && ok || bad "o5.checkpoint discarded"
expect 2 "is inside the input folder sim/meas" $S $R --method fista --iters 3 --out m1 --metrics-json sim/meas/frame_000.png
expect 2 "is inside the input folder sim/meas" $S $R --method fista --iters 3 --out sim/meas/sub
expect 2 "is not a file stinr wrote" $S montage --out sim/gt/frame_000.png sim/meas/frame_000.png
same sim
echo notes >notes.txt
expect 2 "notes.txt: exists and is not a file stinr wrote; choose another name, or pass --force" \
  $S $R --method fista --iters 3 --out m1 --metrics-json notes.txt
[ "$(cat notes.txt)" = notes ] && [ ! -e m1 ] && ok || bad "notes.txt replaced or m1 written"
expect 0 "" $S $R --method fista --iters 3 --out m1 --metrics-json m1.json
expect 0 "" $S $R --method fista --iters 4 --out m1 --metrics-json m1.json   # its own metrics: replaced
grep -q '"iterations": 4' m1.json && ok || bad "m1.json not replaced"
expect 2 "frame_000.png is one of the files --out m1 holds" $S $R --method fista --iters 3 --out m1 --metrics-json m1/frame_000.png
expect 0 "" $S $R --method fista --iters 3 --out m1 --metrics-json m1/metrics.json
[ -f m1/metrics.json ] && grep -q '"metrics.json"' m1/.stinr-output && ok || bad "metrics.json not published with m1/"
expect 2 "was written by 'stinr reconstruct', not by 'stinr montage'" $S montage --out m1.json sim/gt/frame_000.png
expect 0 "" $S montage --out mont.png sim/gt/frame_000.png
expect 0 "" $S montage --out mont.png sim/gt/frame_001.png                       # its own montage: replaced
expect 0 "" $S montage --out notes.txt sim/gt/frame_001.png --force
expect 2 "holds the output of 'stinr simulate', not of 'stinr reconstruct'" $S $R --method fista --iters 3 --out work/sim
same work
echo mine >m1/added.txt
expect 2 "holds files stinr did not write there \(added.txt\)" $S $R --method fista --iters 3 --out m1
[ -f m1/added.txt ] && ok || bad "m1/added.txt lost"
rm m1/added.txt
# "Unchanged" is judged by each file's CRC-32 in the marker, not by its name (fixed 2026-12-25): an edited
# run.json or another picture as frame_000.png makes the folder someone else's.
cp m1/run.json run_saved.json && cp m1/frame_000.png frame_saved.png
echo '{"edited": true}' >m1/run.json
expect 2 "m1: holds files changed since stinr wrote them \(run.json\).*pass --force" $S $R --method fista --iters 3 --out m1
grep -q edited m1/run.json && ok || bad "an edited run.json was replaced"
cp run_saved.json m1/run.json && cp sim/gt/frame_001.png m1/frame_000.png
expect 2 "holds files changed since stinr wrote them \(frame_000.png\)" $S $R --method fista --iters 3 --out m1
cmp -s m1/frame_000.png sim/gt/frame_001.png && ok || bad "a replaced frame_000.png was replaced again"
cp frame_saved.png m1/frame_000.png
expect 0 "" $S $R --method fista --iters 3 --out m1   # as stinr wrote it again: its own
# Checked again at publish: a file added to OUT during the rerun, or a --metrics-json file that
# appeared, is kept and the publish refused by name (the run waits for the test's change).
during() {  # CHANGE CMD...: runs CMD, makes CHANGE (a shell command) once it is about to publish
  local change=$1
  shift
  rm -f go.flag
  (STINR_TEST_PUBLISH_WAIT=go.flag exec "$@" >/dev/null 2>err_d.txt) &
  local p=$!
  for _ in $(seq 1 2400); do grep -q "before publishing" err_d.txt 2>/dev/null && break; sleep 0.05; done
  eval "$change"
  touch go.flag
  wait $p
}
during "echo mine >m1/during.txt" $S $R --method fista --iters 3 --out m1; rc=$?
[ $rc = 2 ] && grep -q "m1: files were added or changed in it while stinr was working (during.txt); nothing was replaced" err_d.txt &&
  [ "$(cat m1/during.txt)" = mine ] && [ -f m1/frame_000.png ] && ok || bad "publish over an added file: exit $rc: $(tail -1 err_d.txt)"
rm m1/during.txt
during "cp sim/gt/frame_002.png m1/frame_001.png" $S $R --method fista --iters 3 --out m1; rc=$?
[ $rc = 2 ] && grep -q "changed in it while stinr was working (frame_001.png)" err_d.txt && cmp -s m1/frame_001.png sim/gt/frame_002.png &&
  ok || bad "publish over a changed file: exit $rc: $(tail -1 err_d.txt)"
expect 0 "" $S $R --method fista --iters 3 --out m1 --force
during "echo mine >late.json" $S $R --method fista --iters 3 --out m1b --metrics-json late.json; rc=$?
[ $rc = 2 ] && grep -q "late.json: a file stinr did not write appeared there" err_d.txt && [ "$(cat late.json)" = mine ] && [ ! -e m1b ] &&
  ok || bad "a --metrics-json file made during the run: exit $rc: $(tail -1 err_d.txt)"
# Files put into OUT.checkpoint/ stay there (and the folder with them), after a resume too.
{ (STINR_TEST_KILL_AFTER_CHECKPOINT=1 exec $S $R --method inr --preset tiny --iters 300 --checkpoint-every 20 --device cpu --out o6 >/dev/null 2>&1); } 2>/dev/null
echo mine >o6.checkpoint/notes.txt
$S reconstruct --resume o6 >/dev/null 2>err_o6.txt; rc=$?
[ $rc = 0 ] && [ "$(cat o6.checkpoint/notes.txt)" = mine ] && [ ! -e o6.checkpoint/checkpoint.bin ] && grep -q "kept o6.checkpoint" err_o6.txt &&
  [ -f o6/frame_000.png ] && ok || bad "a file in o6.checkpoint/ at resume: exit $rc: $(tail -1 err_o6.txt), $(ls o6.checkpoint 2>&1 | tr '\n' ' ')"
during "echo mine >o7.checkpoint/notes.txt" $S $R --method inr --preset tiny --iters 300 --checkpoint-every 20 --device cpu --out o7; rc=$?
[ $rc = 0 ] && [ "$(cat o7.checkpoint/notes.txt)" = mine ] && [ -f o7/frame_000.png ] && ok || bad "a file in o7.checkpoint/ during the run: exit $rc: $(tail -1 err_d.txt)"
# An interrupted rerun over a finished output: the old one stays, the partial frames go beside.
snapshot m1
env --default-signal=INT $S $R --method fista --iters 100000 --window 1 --device cpu --out m1 >/dev/null 2>err_m1.txt &
pid=$!
for _ in $(seq 1 600); do grep -q "it [0-9]*/100000" err_m1.txt 2>/dev/null && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
[ $rc = 130 ] && grep -q "the frames so far are in m1.partial/ (m1/ still holds the earlier result)" err_m1.txt && ok || bad "rerun SIGINT: exit $rc: $(tail -1 err_m1.txt)"
same m1
grep -q '"partial": true' m1.partial/.stinr-output && ok || bad "no m1.partial/"
expect 0 "" $S $R --method fista --iters 3 --out m1
[ ! -e m1.partial ] && ok || bad "m1.partial/ left after a complete rerun"

# 3c. Special files are refused by name without being opened (a FIFO would block, a device never
# end); a closed pipe on stdout or stderr does not stop the work.
mkfifo sp.png sp.toml
ln -s /dev/urandom rand.png
ln -s loop_b.png loop_a.png && ln -s loop_a.png loop_b.png
cp -r sim simfifo && mkfifo simfifo/meas/zz.png
expect 2 "sp.png: is a FIFO" timeout 20 $S reconstruct --psf sp.png --meas sim/meas --method fista --out sp1
expect 2 "sp.toml: is a FIFO" timeout 20 $S --config sp.toml $R --method fista --out sp1
expect 2 "/dev/zero: is a device" timeout 20 $S --config /dev/zero $R --method fista --out sp1
expect 2 "rand.png: is a device" timeout 20 $S reconstruct --psf rand.png --meas sim/meas --method fista --out sp1
expect 2 "loop_a.png: a loop of symbolic links" timeout 20 $S reconstruct --psf loop_a.png --meas sim/meas --method fista --out sp1
expect 2 "simfifo/meas/zz.png: is a FIFO" timeout 20 $S reconstruct --psf sim/psf.png --meas simfifo/meas --method fista --out sp1
expect 2 "sp.png: is a FIFO" timeout 20 $S plan --psf sp.png --meas sim/meas
expect 2 "sp.png: is a FIFO" timeout 20 $S eval --gt sp.png --rec sim/gt/frame_000.png
[ ! -e sp1 ] && ok || bad "sp1 written"
$S $R --method fista --iters 20 --device cpu --out piped 2>&1 | head -1 >/dev/null
rc=${PIPESTATUS[0]}
[ $rc = 0 ] && [ -f piped/frame_003.png ] && ok || bad "reconstruct into a closed pipe: exit $rc"
$S $R --method inr --preset tiny --iters 30 --device cpu --out piped_inr 2>&1 | head -1 >/dev/null
rc=${PIPESTATUS[0]}
[ $rc = 0 ] && [ -f piped_inr/parameters.f32 ] && ok || bad "INR into a closed pipe: exit $rc"
$S reconstruct --help | head -1 >/dev/null
rc=${PIPESTATUS[0]}
[ $rc = 0 ] && ok || bad "--help into a closed pipe: exit $rc"

# 3d. A write that fails is exit 5 with nothing half-published: over the file size limit (SIGXFSZ
# ignored, so the write fails with EFBIG) the output is not published and no temporary is left.
# (The first file over 8 KiB is loss.png: the PNG writer's message.)
(ulimit -f 8
 expect 5 "writing (PNG )?failed \(File too large\)" $S $R --method fista --iters 3 --device cpu --save npy --out big
 echo "$pass $fail" >"$T/subshell")
read -r pass fail <"$T/subshell"
[ ! -e big ] && ! ls -d big.stinr-* 2>/dev/null && ok || bad "big/ or its temporaries left after a failed write"
# SIGINT in the default INR's warm start (FISTA-TV frames, then the INR fitted to them) ends the
# run within a second, exit 130, saying nothing is left to resume.
$S simulate --scene hydra --frames 8 --size 96 128 --photons 50 --seed 3 --out wsim >/dev/null 2>&1
for phase in "fista frames" "inr warm start"; do
  rm -rf wint
  env --default-signal=INT $S reconstruct --psf wsim/psf.png --meas wsim/meas --method inr --motion on --warm-start 100000 --device cpu --out wint 2>err_w.txt &
  pid=$!
  for _ in $(seq 1 1200); do grep -q "\[$phase" err_w.txt 2>/dev/null && break; sleep 0.05; done
  t0=$(date +%s%N)
  kill -INT $pid
  wait $pid
  rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
  [ $rc = 130 ] && [ $ms -lt 1000 ] && grep -q "interrupted in the INR's warm start" err_w.txt && ok ||
    bad "SIGINT in the warm start ($phase): exit $rc after $ms ms: $(tail -1 err_w.txt)"
done

# 4. Invalid values are refused by name, never replaced by the default.
for a in "--lr-object 0" "--lr-object -0.01" "--lr-object nan" "--lr-decay 0" "--lr-decay nan" "--ema -0.5" \
  "--frames-per-step -2" "--enc-max-freq -8" "--coarse-to-fine -1" "--motion-xy-levels -1" "--lr-object 1e6" \
  "--lr-motion 1e6" "--frames-per-step 9" "--checkpoint-every -3" "--tv -1" "--tv-factor nan" "--motion-prior -0.1" "--motion-tv -1e-3" "--motion-tv inf" "--motion-gate -1" "--motion-gate nan"; do
  expect 2 "^stinr: error: ${a%% *} .*must be" $S $R --method inr --preset tiny --out bad $a
done
printf '[reconstruct]\nlr-object = -1\n' >neg.toml
expect 2 "from the config file neg.toml" $S --config neg.toml $R --method inr --out bad
expect 2 "applies to --method inr or fista-st only" $S $R --method fista --out bad --checkpoint-every 5
for a in "--lr-object 0.1" "--ema 0.5" "--motion on" "--patience 10" "--tv-factor 0.3" "--motion-prior 0.01" "--motion-tv 0.01" "--motion-gate 1"; do
  expect 2 "applies to --method inr only" $S $R --method fista --out bad $a
done
for a in "--preset small" "--seed 3"; do expect 2 "applies to --method udn and inr only" $S $R --method fista --out bad $a; done
for a in "--lr 0.1" "--udn-warm-start" "--noise-stop on"; do expect 2 "applies to --method udn only" $S $R --method inr --out bad $a; done
expect 2 "applies to --method admm only" $S $R --method fista --out bad --mu1 1e-6
expect 2 "applies to --method wiener only" $S $R --method fista --out bad --lambda 1
expect 2 "applies to fista, fista-avg, fista-st, admm and inr only" $S $R --method wiener --out bad --tv 1e-3
expect 2 "applies to --scene" $S simulate --video sim/gt --frames 2 --size 24 32 --photons 10 --channels 3 --out bad
expect 2 "applies to --psf FILE" $S simulate --scene hydra --frames 2 --size 24 32 --photons 10 --bg corner --out bad
[ ! -e bad ] && ok || bad "bad/ written"

# 4b. Values read strictly (issue 24): no empty value read as 0, no octal, no wrapped sign; options
# of the Motion MLP refused without motion; a display gamma that means nothing refused.
for a in --iters --tv --checkpoint-every --seed; do
  expect 2 "^$a: an empty value: give a number" $S $R --method inr --preset tiny --out bad "$a" ""
done
expect 2 "^--iters: 1 required INT missing" $S $R --method inr --preset tiny --out bad --iters=
expect 2 "^--iters: '010': a leading zero \(C would read it as octal\)" $S $R --method fista --out bad --iters 010
expect 2 "^--iters: '0x10': expected a whole number" $S $R --method fista --out bad --iters 0x10
expect 2 "^--tv: '0x1p-3': hexadecimal" $S $R --method fista --out bad --tv 0x1p-3
expect 2 "^--seed: '18446744073709551616': out of range \(more than 64 bits\)" $S $R --method fista --out bad --seed 18446744073709551616
expect 2 "--bg '0x10': expected none, corner or a non-negative number" $S $R --method fista --out bad --bg 0x10
expect 2 "^--seed: '-1': must not be negative" $S $R --method inr --preset tiny --out bad --seed -1
expect 2 "^--iters: ' 5': spaces around the number" $S $R --method fista --out bad --iters " 5"
printf '[reconstruct]\niters = "010"\n' >octal.toml
expect 2 "leading zero .*\(from the config file octal.toml\)" $S --config octal.toml $R --method fista --out bad
expect 2 "^stinr: error: --lr-motion 0.01: applies to a model with motion, and motion is off" \
  $S $R --method inr --preset tiny --motion off --lr-motion 0.01 --out bad
expect 2 "^stinr: error: --motion-prior 0.1: applies to a model with motion" $S $R --method inr --motion off --motion-prior 0.1 --out bad
expect 2 "^stinr: error: --motion-tv 0.01: applies to a model with motion" $S $R --method inr --motion off --motion-tv 0.01 --out bad
expect 2 "^stinr: error: --motion-gate 1: applies to a model with motion" $S $R --method inr --motion off --motion-gate 1 --out bad
expect 2 "^stinr: error: --motion-gate 1: does not go with the motion-TV prior \(0.01\): give one of them" \
  $S $R --method inr --motion-gate 1 --motion-tv 0.01 --out bad
# The motion priors are weighed against the plan's noise estimate: refused with a named preset, not ignored.
expect 2 "^stinr: error: --motion-prior 0.001: is weighed against the plan's noise estimate: needs the preset auto" \
  $S $R --method inr --preset tiny --motion-prior 1e-3 --out bad
expect 2 "^stinr: error: --motion-tv 0.01: is weighed against the plan's noise estimate" $S $R --method inr --preset small --motion-tv 0.01 --out bad
expect 2 "^stinr: error: --motion-gate 1: is weighed against the plan's noise estimate" $S $R --method inr --preset small --motion-gate 1 --out bad
expect 2 "^stinr: error: --display-gamma 1e-300: must be a finite number in \[0.1, 10\]" $S $R --method fista --display-gamma 1e-300 --out bad
expect 2 "^stinr: error: --fps 0: must be a finite number in \[0.1, 240\]" $S $R --method fista --video gif --fps 0 --out bad
expect 2 "^stinr: error: --fps 25: applies to --video" $S $R --method fista --fps 25 --out bad
expect 2 "^stinr: error: --holdout 0.0001: holds out about 0.307 of a window's 3072 measurement values; validation needs at least 100" \
  $S $R --method inr --preset tiny --holdout 1e-4 --out bad
[ ! -e bad ] && ok || bad "bad/ written"

# 5. No exit 0 with garbage.
expect 2 "every measurement is zero" $S simulate --scene hydra --frames 2 --size 24 32 --photons 1e-6 --seed 1 --out zero
[ ! -e zero ] && ok || bad "zero/ written"
python3 - <<'EOF' || true
import struct
def npy(path, shape_text, data=b""):
    h = "{'descr': '<f4', 'fortran_order': False, 'shape': %s, }" % shape_text
    h += " " * ((64 - (10 + len(h) + 1) % 64) % 64) + "\n"
    open(path, "wb").write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h)) + h.encode() + data)
npy("neg.npy", "(32, -32)", b"\0" * 4096)
npy("huge.npy", "(10000, 10000)", b"\0" * 16)
npy("const.npy", "(16, 16)", struct.pack("<f", 0.5) * 256)
import random
random.seed(1)
npy("psf6.npy", "(6, 6)", b"".join(struct.pack("<f", random.random()) for _ in range(36)))
npy("meas6.npy", "(2, 6, 6)", b"".join(struct.pack("<f", random.random()) for _ in range(72)))
EOF
expect 2 "not a list of non-negative integers" $S eval --gt neg.npy --rec neg.npy
expect 2 "data truncated: shape \(10000, 10000\) needs 400000000 bytes" $S eval --gt huge.npy --rec huge.npy
expect 2 "the truth is constant" $S eval --gt const.npy --rec const.npy
python3 - <<'EOF' || true
import struct, zlib, os
def png16(path, w, h, v):
    raw = b"".join(b"\0" + struct.pack(">H", v) * w for _ in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, 0, 0, 0, 0)) +
                           chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
os.makedirs("satmeas", exist_ok=True)
for i in range(3): png16("satmeas/f%d.png" % i, 32, 24, 65535)
EOF
for m in inr fista udn; do
  expect 2 "satmeas: every value is saturated" $S reconstruct --psf sim/psf.png --meas satmeas --method $m --out sat_$m
  [ ! -e sat_$m ] && ok || bad "sat_$m written"
done
expect 2 "at least 8x8" $S reconstruct --psf psf6.npy --meas meas6.npy --method inr --preset tiny --out t6
[ ! -e t6 ] && ok || bad "t6/ written"
# The divergence guard: a huge rate rolls back, halving it, and the run either recovers or
# stops with exit 3 naming the rates; never exit 0 with white or black frames.
$S $R --method inr --preset tiny --iters 60 --lr-object 1 --lr-motion 1 --out diverge >out.txt 2>err.txt
rc=$?
if [ $rc = 0 ]; then [ -f diverge/frame_000.png ] && ok || bad "diverge: exit 0 without output"
elif [ $rc = 3 ]; then grep -q "lower lr_object" err.txt && [ ! -e diverge ] && ok || bad "diverge: exit 3 without the rates named"
else bad "diverge: exit $rc"; fi

# 6. The memory budget: an INR that does not fit is refused before it allocates (exit 3), with
# what would fit; the suggestion then runs under the same limit. (ulimit -v bounds what stinr
# counts as available: the limit less the address space mapped and the worker threads' malloc
# arenas, 64 MiB each; the CPU backend.)
$S simulate --scene hydra --frames 2 --size 128 128 --photons 200 --seed 3 --out msim >/dev/null 2>&1 || bad "msim"
(ulimit -v 400000
 expect 3 "the INR needs about 28[0-9.]* MiB .* this would fit: the preset medium" $S reconstruct --psf msim/psf.png --meas msim/meas \
   --method inr --preset paper --iters 1 --device cpu --out mem
 [ ! -e mem ] && ok || bad "mem/ written"
 expect 0 "" $S reconstruct --psf msim/psf.png --meas msim/meas --method inr --preset medium --iters 1 --device cpu --out mem
 # The untrained network's need is counted the same way (its parts built on a backend that
 # runs nothing): the paper network at 128x128 is about 246 MiB, refused; the small one runs
 # under the same limit (both frames' steps; one step leaves it worse than the zero image,
 # which the result check refuses: exit 3, nothing written).
 expect 3 "udn: the udn-paper network needs 0.25[0-9]* GB for frames of 128x128" $S reconstruct --psf msim/psf.png \
   --meas msim/meas --method udn --preset udn-paper --iters 1 --device cpu --out memu
 [ ! -e memu ] && ok || bad "udn: memu/ written"
 expect 3 "udn frame 1\] it 1/1" $S reconstruct --psf msim/psf.png --meas msim/meas --method udn --preset udn-small --iters 1 \
   --device cpu --out memu
 echo "$pass $fail" >"$T/subshell")
read -r pass fail <"$T/subshell"
rm -rf mem memu
# Where the batched step (2 frames' activations) does not fit but frame by frame does, it runs
# frame by frame and says so.
(ulimit -v 600000
 expect 0 "the INR runs each step frame by frame: the batched step needs about" $S reconstruct --psf msim/psf.png \
   --meas msim/meas --method inr --preset paper --iters 1 --device cpu --out mem
 echo "$pass $fail" >"$T/subshell")
read -r pass fail <"$T/subshell"

# 7. Checkpoint and resume, bit-identical, on each backend given in STINR_ROBUST_BACKENDS.
for dev in ${STINR_ROBUST_BACKENDS:-cpu}; do
  C="$S $R --method inr --preset tiny --iters 400 --device $dev"
  $C --out full_$dev >/dev/null 2>&1 || bad "$dev: uninterrupted run failed"
  # SIGKILL at a step we do not choose (a checkpoint every 20 steps), then --resume.
  $C --checkpoint-every 20 --out kill_$dev >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do [ -f kill_$dev.checkpoint/checkpoint.bin ] && break; sleep 0.05; done
  sleep 0.$((RANDOM % 5))
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  if [ -d kill_$dev ] && [ ! -d kill_$dev.checkpoint ]; then
    echo "note: $dev run finished before the kill; resume not exercised"
  else
    expect 0 "" $S reconstruct --resume kill_$dev
  fi
  for f in full_$dev/*; do identical "$f" "kill_$dev/$(basename "$f")" && ok || bad "$dev: $(basename "$f") differs after kill and resume"; done
  [ ! -e kill_$dev.checkpoint ] && ok || bad "$dev: checkpoint left after a complete run"
  # SIGINT: a checkpoint and the frames so far, exit 130; then --resume.
  env --default-signal=INT $C --out int_$dev >/dev/null 2>err_int.txt &
  pid=$!
  for _ in $(seq 1 600); do grep -q "it [0-9]*/400" err_int.txt 2>/dev/null && break; sleep 0.05; done
  kill -INT $pid
  wait $pid
  rc=$?
  if [ $rc = 130 ]; then
    grep -q "partial" int_$dev/.stinr-output && [ -f int_$dev/frame_000.png ] && ok || bad "$dev: no partial frames after SIGINT"
    expect 2 "only --device may be given" $S reconstruct --resume int_$dev --iters 5
    expect 0 "" $S reconstruct --resume int_$dev
    for f in full_$dev/*; do identical "$f" "int_$dev/$(basename "$f")" && ok || bad "$dev: $(basename "$f") differs after SIGINT and resume"; done
  elif [ $rc = 0 ]; then echo "note: $dev run finished before SIGINT"
  else bad "$dev: SIGINT gave exit $rc"; fi
done
# --preset auto (the plan) resumes bit-identically too: the plan is made again from the same data;
# with validation (--holdout: its best loss, step and parameters are in the checkpoint) and a
# warm start (done before the first checkpoint, not repeated on resume).
# kill_resume NAME ARGS...: ARGS run whole into NAMEfull, and into NAMEkill with a checkpoint
# every 20 steps, killed at the first and resumed: the same files.
kill_resume() {
  local name=$1
  shift
  "$@" --out ${name}full >/dev/null 2>&1 || bad "$name: uninterrupted run failed"
  "$@" --checkpoint-every 20 --out ${name}kill >/dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 1 600); do [ -f ${name}kill.checkpoint/checkpoint.bin ] && break; sleep 0.05; done
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  if [ -d ${name}kill.checkpoint ]; then expect 0 "" $S reconstruct --resume ${name}kill; else echo "note: $name run finished before the kill"; fi
  for f in ${name}full/*; do identical "$f" "${name}kill/$(basename "$f")" && ok || bad "$name: $(basename "$f") differs after kill and resume"; done
}
kill_resume auto $S $R --method inr --motion on --iters 300 --holdout 0.2 --warm-start 30 --device cpu  # the sim is bright: force the INR
# fp16 storage resumes bit-identically too (--precision is among the recorded arguments; the
# half copy of the weights is made again from the restored fp32 parameters).
kill_resume fp16 $S $R --method inr --preset tiny --iters 400 --precision fp16 --device cpu
cmp -s fp16full/parameters.f32 full_cpu/parameters.f32 && bad "fp16: the same parameters as fp32" || ok
# SIGINT during a frame-by-frame method: the frames so far, marked partial, exit 130.
#   sigint OUT ARGS...: runs reconstruct ARGS --out OUT, interrupts it at its first progress line
#   (100000 iterations), leaves its stderr in err_OUT.txt and its exit status in $rc.
sigint() {
  local out=$1
  shift
  env --default-signal=INT $S $R "$@" --out "$out" >/dev/null 2>"err_$out.txt" &
  local pid=$!
  for _ in $(seq 1 600); do grep -q "it [0-9]*/100000" "err_$out.txt" 2>/dev/null && break; sleep 0.05; done
  kill -INT $pid
  wait $pid
  rc=$?
}
sigint fint --method fista --iters 100000 --window 1 --device cpu
[ $rc = 130 ] && grep -q "interrupted: .*stopped at iteration" err_fint.txt && ok || bad "fista SIGINT: exit $rc: $(tail -1 err_fint.txt)"
grep -q '"partial": true' fint/.stinr-output && [ -f fint/frame_003.png ] && ok || bad "fista SIGINT: no partial frames"
# The same for the untrained network, frame by frame: its message names the frame and step.
sigint uint --method udn --iters 100000 --device cpu
[ $rc = 130 ] && grep -q "interrupted: no frame is complete, the batch from frame 0 stopped at iteration [0-9]* of 100000.*udn keeps no checkpoint: rerun it$" err_uint.txt && ok || bad "udn SIGINT: exit $rc: $(tail -1 err_uint.txt)"
grep -q '"partial": true' uint/.stinr-output && [ -f uint/frame_000.png ] && ok || bad "udn SIGINT: no partial frames"
# A kill right after each checkpoint a run writes (STINR_TEST_KILL_AFTER_CHECKPOINT=k, k = 1, 2,
# ... until the run ends on its own), resumed: the same files as the uninterrupted run, whichever
# step the kill falls on, the step of an early stop included.
#   kill_every NAME ARGS...
kill_every() {
  local name=$1 k rc d f
  shift
  "$@" --out ${name}_full >/dev/null 2>&1 || { bad "$name: uninterrupted run failed"; return; }
  for k in $(seq 1 60); do
    rm -rf ${name}_k ${name}_k.checkpoint
    (STINR_TEST_KILL_AFTER_CHECKPOINT=$k exec "$@" --out ${name}_k >/dev/null 2>&1)
    rc=$?
    [ $rc = 0 ] && break
    [ $rc = 137 ] || { bad "$name: kill after checkpoint $k: exit $rc"; return; }
    $S reconstruct --resume ${name}_k >/dev/null 2>err_$name.txt || { bad "$name: resume after checkpoint $k: $(tail -1 err_$name.txt)"; continue; }
    d=""
    for f in ${name}_full/*; do identical "$f" "${name}_k/$(basename "$f")" || d="$d $(basename "$f")"; done
    [ -z "$d" ] && ok || bad "$name: killed after checkpoint $k and resumed:$d differ"
  done
  [ $k -gt 2 ] && ok || bad "$name: only $((k - 1)) checkpoint(s) exercised"
}
I="$S $R --method inr --preset tiny --save npy --device cpu"
kill_every patience $I --iters 3000 --patience 60 --checkpoint-every 20
kill_every windows $I --window 2 --holdout 0.2 --checkpoint-every 50 --iters 800
kill_every half $I --precision fp16 --iters 200 --checkpoint-every 40
kill_every grids $I --object-grid 12 --motion-grid 4 --iters 200 --checkpoint-every 40
# Space-time TV over windows sharing a frame (a checkpoint inside each window and between).
kill_every st $S $R --method fista-st --window 3 --overlap 1 --iters 100 --save npy --device cpu --checkpoint-every 30
# Damage to a checkpoint is refused by name, never resumed into another result: a flipped byte
# anywhere (each section's checksum), and values out of range under valid checksums.
(STINR_TEST_KILL_AFTER_CHECKPOINT=2 exec $I --iters 400 --checkpoint-every 20 --out dmg >/dev/null 2>&1)
cp dmg.checkpoint/checkpoint.bin dmg_good.bin
python3 - <<'EOF' >dmg_cases.txt
import re, zlib
raw = open("dmg_good.bin", "rb").read()
def sections(b):
    head, rest = b.split(b"\n", 1)
    out = {}
    for name in (b"options", b"caller", b"state", b"arrays"):
        line, rest = rest.split(b"\n", 1)
        _, n, _ = line.split(b" ")
        out[name], rest = rest[:int(n)], rest[int(n):]
    return head, out
def build(head, sec):
    b = head + b"\n"
    for name in (b"options", b"caller", b"state", b"arrays"):
        b += name + b" %d %08x\n" % (len(sec[name]), zlib.crc32(sec[name])) + sec[name]
    return b + b"end %08x\n" % zlib.crc32(b)
head, sec = sections(raw)
n = 0
for at in (3, len(raw) // 3, len(raw) // 2, len(raw) - 30, len(raw) - 3):  # flipped bits
    b = bytearray(raw); b[at] ^= 0x01
    open("dmg_%d.bin" % n, "wb").write(b); print(n, "checksum|damaged checkpoint|format"); n += 1
for key, value in ((b"k", b"4294967296"), (b"lr_scale", b"0x0p+0"), (b"holdout_step", b"-999999"),
                   (b"params", b"100000000"), (b"order_pos", b"99"), (b"window_f0", b"-1")):
    s = dict(sec)
    s[b"state"] = re.sub(rb"(?m)^" + key + rb" .*$", key + b" " + value, s[b"state"])
    open("dmg_%d.bin" % n, "wb").write(build(head, s)); print(n, "damaged checkpoint \\('" + key.decode() + "'"); n += 1
for bad_line, why in ((b"iters 12x", "'options' holds iters '12x': expected an integer"),
                      (b"no_such 1", "'options' holds no_such"), (b"tv", "'options' holds a line that is not NAME VALUE")):
    s = dict(sec)
    s[b"options"] = sec[b"options"] + bad_line + b"\n"
    open("dmg_%d.bin" % n, "wb").write(build(head, s)); print(n, re.escape("damaged checkpoint (" + why)); n += 1
s = dict(sec)
s[b"options"] = s[b"options"].replace(b"method inr", b"method magic")
open("dmg_%d.bin" % n, "wb").write(build(head, s)); print(n, "damaged checkpoint \\('options' names no method"); n += 1
open("dmg_%d.bin" % n, "wb").write(raw[: len(raw) // 2]); print(n, "damaged checkpoint")
EOF
while read -r i pat; do
  cp dmg_$i.bin dmg.checkpoint/checkpoint.bin
  expect 2 "$pat" $S reconstruct --resume dmg
  [ ! -e dmg ] && ok || bad "damaged checkpoint $i: dmg/ written"
done <dmg_cases.txt
cp dmg_good.bin dmg.checkpoint/checkpoint.bin
expect 0 "" $S reconstruct --resume dmg
# One run at a time: a second run or a resume on a live output is refused, naming the process.
$I --iters 100000 --checkpoint-every 20 --out live >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do [ -f live.checkpoint/checkpoint.bin ] && break; sleep 0.05; done
expect 2 "live: another stinr run is writing it \(pid $pid\)" $I --iters 10 --out live --force
expect 2 "live: another stinr run is writing it \(pid $pid\)" $S reconstruct --resume live
kill -9 $pid; wait $pid 2>/dev/null
[ -f live.lock ] && grep -q "stinr lock pid $pid" live.lock && ok || bad "live.lock does not name the run"
# A kill between publish's two renames: the next run puts the complete output back first.
$S $R --method fista --iters 3 --device cpu --out pub >/dev/null 2>&1
mv pub pub.stinr-new-99999999
expect 2 "no such file" $S reconstruct --psf sim/psf.png --meas nothere --method fista --out pub
[ -f pub/frame_000.png ] && [ ! -e pub.stinr-new-99999999 ] && ok || bad "pub/ not recovered"
# A checkpoint from other inputs is refused.
cp -r sim sim_b
$S reconstruct --psf sim_b/psf.png --meas sim_b/meas --method inr --preset tiny --iters 2000 --device cpu --checkpoint-every 10 --out chg >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do [ -f chg.checkpoint/checkpoint.bin ] && break; sleep 0.05; done
kill -9 $pid; wait $pid 2>/dev/null
cp sim/meas/frame_001.png sim_b/meas/frame_000.png
expect 2 "changed since the checkpoint" $S reconstruct --resume chg

echo "robustness: $pass passed, $fail failed"
echo "$pass passed, $fail failed"
[ $fail = 0 ]
