#!/usr/bin/env bash
# stinr bench tradeoff on one scene benchmark case (--split): the rows, the Pareto front and
# the summary, the JSON and the plot, and what it refuses before any work.
#   bench_tradeoff.sh STINR TMPDIR
set -u
S=$1
T=$2
rm -rf "$T" && mkdir -p "$T" && cd "$T" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
sel="--split test --classes still --photons 50 --psfs microlens --presets tiny --steps 30 --device cpu"
id=test-still-p50-microlens-2063
$S bench tradeoff $sel --plot t.png >run.log 2>&1 || fail "run: $(tail -3 run.log)"
for run in fista-tv averaged space-time tiny; do
  grep -Eq "^$id +50 +$run " run.log || fail "no row for $run: $(cat run.log)"
done
# One run at least is on the front, and the summary counts every run once.
grep -Eq "^$id .* yes$" run.log || fail "no run on the front: $(cat run.log)"
grep -Eq "^tiny +[01]/1 " run.log || fail "no summary row for tiny: $(cat run.log)"
[ -s t.png ] || fail "t.png not written"
$S bench tradeoff $sel --json >run.json 2>progress.log || fail "json: $(tail -3 progress.log)"
/usr/bin/python3 - run.json <<'PY' || fail "bad JSON: $(head -c 400 run.json)"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["split"] == "test", j.keys()
runs = {r["preset"]: r for r in j["runs"]}
assert set(runs) == {"fista-tv", "averaged", "space-time", "tiny"}, runs.keys()
assert any(r["on_front"] for r in j["runs"])
assert all(r["final_psnr"] > 5 and r["seconds_total"] > 0 for r in j["runs"])
assert len(runs["tiny"]["curve"]) >= 2
assert {s["run"] for s in j["summary"]} == {"fista-tv", "averaged", "space-time", "tiny"}
PY
# Your own data with its truth (here the case as `bench scenes --export` writes it): one case, the
# photons estimated from it, and --csv a row per curve point.
$S bench scenes --split test --classes still --photons 50 --psfs microlens --export ex >/dev/null 2>&1 || fail "export"
$S bench tradeoff --psf ex/$id/psf.png --meas ex/$id/meas --gt ex/$id/gt --presets tiny --steps 30 --device cpu --csv t.csv \
  >user.log 2>&1 || fail "user data: $(tail -3 user.log)"
grep -Eq "^ex/$id/meas +[0-9.]+ +tiny " user.log || fail "no row for the user's data: $(cat user.log)"
/usr/bin/python3 - t.csv <<'PY' || fail "bad CSV: $(head -5 t.csv)"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert {r["preset"] for r in rows} == {"fista-tv", "averaged", "space-time", "tiny"}, rows[0].keys()
assert len([r for r in rows if r["preset"] == "tiny"]) >= 2  # its curve
assert all(float(r["final_psnr"]) > 5 and float(r["point_seconds"]) >= 0 for r in rows)
PY
$S bench tradeoff --psf ex/$id/psf.png --meas ex/$id/meas --presets tiny 2>err.txt && fail "--psf without --gt accepted"
$S bench tradeoff --psf ex/$id/psf.png --meas ex/$id/meas --gt ex/$id/gt --split test 2>err.txt && fail "--psf with --split accepted"
# Refused before any work: built-in scene options with --split, an unknown class, a --plot over
# a file stinr did not write.
$S bench tradeoff $sel --scenes hydra 2>err.txt && fail "--scenes with --split accepted"
$S bench tradeoff --split test --classes spin --presets tiny 2>err.txt && fail "--classes spin accepted"
grep -q -- "--classes spin" err.txt || fail "--classes spin not named: $(cat err.txt)"
$S bench tradeoff --classes still 2>err.txt && fail "--classes without --split accepted"
echo keep >notes.txt
$S bench tradeoff $sel --plot notes.txt >/dev/null 2>err.txt && fail "--plot over notes.txt accepted"
[ "$(cat notes.txt)" = keep ] || fail "notes.txt changed"
grep -q "notes.txt" err.txt || fail "notes.txt not named: $(cat err.txt)"
echo "bench_tradeoff: passed"
