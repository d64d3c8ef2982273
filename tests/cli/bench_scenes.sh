#!/usr/bin/env bash
# stinr bench scenes end to end on its smallest still case through the microlens PSF (64x48,
# 10 frames, 50 photons: the sweep of FISTA-TV weights, the plan's averaged FISTA, the records,
# the montage, the summary), its resume, and what it refuses before any work.
#   bench_scenes.sh STINR TMPDIR
set -u
S=$1
T=$2
rm -rf "$T" && mkdir -p "$T" && cd "$T" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
sel="--split test --classes still --photons 50 --psfs microlens"
$S bench scenes $sel --out w >run.log 2>&1 || fail "run: $(tail -3 run.log)"
id=test-still-p50-microlens-2063
for f in cases/$id.case.json cases/$id.baselines.json cases/$id.default.json montages/$id.default.png; do
  [ -s "w/$f" ] || fail "w/$f not written"
done
grep -q '"solver": "fista-st"' "w/cases/$id.default.json" || fail "the plan did not run space-time TV on a still scene"
$S bench scenes --summary w >summary.md 2>&1 || fail "summary: $(tail -3 summary.md)"
grep -q "^| $id | 64x48 x10 mono | fista-st | " summary.md || fail "the case's row is missing: $(cat summary.md)"
grep -q "Still scenes (1 cases)" summary.md || fail "no targets"
# Done cases are read back, not run again.
before=$(stat -c %Y "w/cases/$id.default.json")
$S bench scenes $sel --out w >again.log 2>&1 || fail "resume"
[ "$(stat -c %Y "w/cases/$id.default.json")" = "$before" ] || fail "a done case was run again"
# A variant that fails its numerics check on a case is recorded and reported, not the end of the run.
bad="--variant bad --set preset=tiny --set motion=true --set iters=300 --set lr_object=1"
$S bench scenes $sel --out w $bad --no-montages >bad.log 2>&1 || fail "a failing variant ended the benchmark: $(tail -3 bad.log)"
grep -q "^$id  *failed: inr: " bad.log || fail "the failure is not reported: $(cat bad.log)"
[ -s "w/cases/$id.bad.failed.json" ] && [ ! -e "w/cases/$id.bad.json" ] || fail "the failure is not recorded"
$S bench scenes --summary w --variant bad >bad.md 2>&1 || fail "summary of a failed variant: $(cat bad.md)"
grep -q "^- $id: inr: " bad.md || fail "the summary does not list the failed case: $(cat bad.md)"
$S bench scenes $sel --out w $bad --no-montages >bad2.log 2>&1 || fail "resume after a failure"
grep -q "failed" bad2.log && fail "a recorded failure was run again"
# Without baselines their columns read "-", never nan (no output prints NaN).
$S bench scenes $sel --out nb --no-baselines --no-montages >nb.log 2>&1 || fail "--no-baselines: $(tail -3 nb.log)"
grep -qi "nan" nb.log && fail "nan printed: $(cat nb.log)"
grep -q "^$id  *fista-st  *[0-9.]* / [0-9.]*  *- *- *- " nb.log || fail "no row with '-' baselines: $(cat nb.log)"
# Refused before any work: a folder stinr did not make, a bad part, an unknown split or class.
mkdir mine && echo keep >mine/notes.txt
$S bench scenes $sel --out mine >/dev/null 2>&1 && fail "wrote into a folder it did not make"
[ "$(cat mine/notes.txt)" = keep ] && [ "$(ls mine)" = notes.txt ] || fail "mine/ changed"
$S bench scenes $sel --out p --part 3/2 2>err.txt && fail "--part 3/2 accepted"
grep -q -- "--part 3/2" err.txt || fail "--part 3/2 not named: $(cat err.txt)"
$S bench scenes --split train --out p 2>err.txt && fail "--split train accepted"
$S bench scenes --split test --classes spin --out p 2>err.txt && fail "--classes spin accepted"
[ ! -e p ] || fail "p/ written by a refused run"
# --export writes one dataset folder per case; a case's folder that stinr did not make is refused, named by --export.
$S bench scenes $sel --export x >export.log 2>&1 || fail "export: $(tail -3 export.log)"
[ -s "x/$id/psf.png" ] && [ -d "x/$id/meas" ] && [ -d "x/$id/gt" ] || fail "export: x/$id incomplete"
mkdir -p y/$id && echo keep >y/$id/notes.txt
$S bench scenes $sel --export y 2>err.txt && fail "--export over a folder it did not make"
grep -q -- "--export y/$id: is a folder stinr did not make" err.txt || fail "--export not named: $(cat err.txt)"
grep -q -- "--force" err.txt && fail "names --force, which bench scenes does not have: $(cat err.txt)"
[ "$(ls y/$id)" = notes.txt ] || fail "y/$id changed"
echo "bench_scenes: passed"
