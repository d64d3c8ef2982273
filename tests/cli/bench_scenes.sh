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
grep -q '"solver": "fista-avg"' "w/cases/$id.default.json" || fail "the plan did not average a still scene"
$S bench scenes --summary w >summary.md 2>&1 || fail "summary: $(tail -3 summary.md)"
grep -q "^| $id | 64x48 x10 mono | fista-avg | " summary.md || fail "the case's row is missing: $(cat summary.md)"
grep -q "Still scenes (1 cases)" summary.md || fail "no targets"
# Done cases are read back, not run again.
before=$(stat -c %Y "w/cases/$id.default.json")
$S bench scenes $sel --out w >again.log 2>&1 || fail "resume"
[ "$(stat -c %Y "w/cases/$id.default.json")" = "$before" ] || fail "a done case was run again"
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
