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
for run in fista-tv averaged tiny; do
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
assert set(runs) == {"fista-tv", "averaged", "tiny"}, runs.keys()
assert any(r["on_front"] for r in j["runs"])
assert all(r["final_psnr"] > 5 and r["seconds_total"] > 0 for r in j["runs"])
assert len(runs["tiny"]["curve"]) >= 2
assert {s["run"] for s in j["summary"]} == {"fista-tv", "averaged", "tiny"}
PY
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
