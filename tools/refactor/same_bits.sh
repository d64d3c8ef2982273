#!/usr/bin/env bash
# Same bits before and after a change that should not change any result (a refactor):
#   tools/refactor/same_bits.sh OLD_BIN NEW_BIN WORK_DIR
# OLD_BIN and NEW_BIN are copies of build/bin (stinr, its libraries) from the two commits. Each
# runs the same set: the INR (auto with the plan, fast, fp16, checkpointed, on lavapipe), every
# baseline, the UDN, selftest's kernel results and the demo; then every output file is compared
# (loss.csv without its seconds column; metrics.json and run.json hold timings and are skipped,
# the demo's table is compared without its seconds), and a run killed after its first
# checkpoint with OLD_BIN is resumed with NEW_BIN and compared with OLD_BIN's whole run (when the
# checkpoint format is the same). Exit 0 when nothing differs. Takes about 2 minutes on 2 cores.
set -u
old=$(cd "$1" && pwd) new=$(cd "$2" && pwd) work=$3
# WORK_DIR is new or empty, or one this script made before (its old/, new/ and resume/ are
# replaced): nothing else in it is ever deleted.
if [ -d "$work" ] && [ -n "$(ls -A "$work")" ] && [ ! -f "$work/.same_bits" ]; then
  echo "same_bits: $work holds files this script did not make; give a new or empty folder" >&2
  exit 2
fi
mkdir -p "$work" && touch "$work/.same_bits" && work=$(cd "$work" && pwd)
one() {  # one BIN OUT
  local B=$1 O=$2
  rm -rf "$O" && mkdir -p "$O"
  export LD_LIBRARY_PATH=$B
  local S=$B/stinr
  $S simulate --scene hand --frames 6 --size 32 40 --photons 20 --out "$O/sim" --seed 3 >/dev/null 2>&1
  local R="$S reconstruct --psf $O/sim/psf.png --meas $O/sim/meas --gt $O/sim/gt --save npy"
  $R --method inr --out "$O/inr_auto" --iters 300 >"$O/inr_auto.log" 2>&1
  $R --method inr --preset fast --motion on --out "$O/inr_fast" --iters 200 >"$O/inr_fast.log" 2>&1
  $R --method inr --preset tiny --motion on --precision fp16 --out "$O/inr_fp16" --iters 100 >"$O/inr_fp16.log" 2>&1
  $R --method inr --preset tiny --motion on --out "$O/inr_ck" --iters 120 --checkpoint-every 50 >"$O/inr_ck.log" 2>&1
  $R --method inr --preset tiny --motion on --object-grid 12 --motion-grid 4 --coarse-to-fine 0.5 --out "$O/inr_grids" \
    --iters 60 >"$O/inr_grids.log" 2>&1
  for m in fista fista-avg admm; do $R --method $m --out "$O/$m" --iters 40 >"$O/$m.log" 2>&1; done
  $R --method wiener --out "$O/wiener" >"$O/wiener.log" 2>&1
  $R --method udn --out "$O/udn" --iters 20 >"$O/udn.log" 2>&1
  $R --method inr --preset tiny --motion on --out "$O/inr_vk" --iters 30 --device vulkan >"$O/inr_vk.log" 2>&1
  $R --method fista --out "$O/fista_vk" --iters 20 --device vulkan >"$O/fista_vk.log" 2>&1
  $S selftest --backend vulkan --quick 2>&1 | grep -v ' ms\|seed' | sort >"$O/selftest.sorted"
  (cd "$O" && $S demo --out demo >demo.log 2>&1)
}
one "$old" "$work/old"
one "$new" "$work/new"
A=$work/old B=$work/new n=0 bad=0
for f in $(cd "$A" && find . -type f ! -name '*.log' ! -name 'metrics.json' ! -name 'run.json' ! -name '.stinr-output' | sort); do
  n=$((n + 1))
  if [ "$(basename "$f")" = loss.csv ]; then
    col=$(head -1 "$A/$f" | tr ',' '\n' | grep -n '^seconds$' | cut -d: -f1)
    cmp -s <(cut -d, -f"$col" --complement "$A/$f") <(cut -d, -f"$col" --complement "$B/$f") || { echo "differs: $f"; bad=$((bad + 1)); }
  else
    cmp -s "$A/$f" "$B/$f" || { echo "differs: $f"; bad=$((bad + 1)); }
  fi
done
/usr/bin/python3 - "$A/demo/metrics.json" "$B/demo/metrics.json" <<'PY' || bad=$((bad + 1))
import json, sys
a, b = [json.load(open(x)) for x in sys.argv[1:3]]
strip = lambda d: {k: {kk: vv for kk, vv in v.items() if "second" not in kk} for k, v in d.items()}
if strip(a) != strip(b):
    print("differs: the demo's table"); sys.exit(1)
PY
# Kill and resume across the two binaries.
K=$work/resume && rm -rf "$K" && mkdir -p "$K" && cd "$K"
LD_LIBRARY_PATH=$old "$old/stinr" simulate --scene hydra --frames 4 --size 32 32 --photons 20 --out sim >/dev/null 2>&1
C="--psf sim/psf.png --meas sim/meas --method inr --preset tiny --motion on --iters 400 --save npy"
LD_LIBRARY_PATH=$old "$old/stinr" reconstruct $C --out full >/dev/null 2>&1
LD_LIBRARY_PATH=$old "$old/stinr" reconstruct $C --out kill --checkpoint-every 20 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do [ -f kill.checkpoint/checkpoint.bin ] && break; sleep 0.05; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
if LD_LIBRARY_PATH=$new "$new/stinr" reconstruct --resume kill >resume.log 2>&1; then
  for f in full/*; do
    b=$(basename "$f"); [ "$b" = loss.csv ] && continue
    cmp -s "$f" "kill/$b" || { echo "differs after the resume: $b"; bad=$((bad + 1)); }
  done
  echo "resume: a checkpoint of OLD_BIN resumed by NEW_BIN"
elif grep -q 'checkpoint format' resume.log; then
  echo "resume: not compared ($(tail -1 resume.log))"
else
  echo "resume failed: $(tail -2 resume.log)"; bad=$((bad + 1))
fi
echo "same_bits: $n files compared, $bad differ"
[ "$bad" = 0 ]
