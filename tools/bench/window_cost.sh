#!/usr/bin/env bash
# The time and memory of one INR window against its pixels and frames (docs/scale.md): a
# simulated hydra at 20 photons, one window of F frames at S x S pixels, the plan's model with
# the Motion MLP on (--motion on), its full schedule; the figures from each run.json.
#   tools/bench/window_cost.sh STINR WORK [SIZES] [FRAMES] [THREADS]
# (defaults "32 64 96", "8 16 25", every core). Prints a markdown table.
set -euo pipefail
S=$1
W=$2
sizes=${3:-32 64 96}
frames=${4:-8 16 25}
threads=${5:-$(nproc)}
mkdir -p "$W"
echo "| pixels | frames | steps | s per step | s total | peak MiB |"
echo "|---|---|---|---|---|---|"
for n in $sizes; do
  for f in $frames; do
    d="$W/sim_${n}_$f"
    [ -d "$d/meas" ] || "$S" simulate --scene hydra --frames "$f" --size "$n" "$n" --photons 20 --seed 1 --out "$d" --force >/dev/null
    STINR_THREADS=$threads "$S" reconstruct --psf "$d/psf.png" --meas "$d/meas" --method inr --motion on --window "$f" \
      --device cpu --out "$W/rec_${n}_$f" --force >/dev/null 2>"$W/err_${n}_$f.txt"
    /usr/bin/python3 -c "
import json, sys
j = json.load(open(sys.argv[1]))
print('| %dx%d | %d | %d | %.4f | %.1f | %.0f |' % ($n, $n, $f, j['steps'], j['seconds_per_step'], j['seconds_total'], j['peak_memory_mib']))" \
      "$W/rec_${n}_$f/run.json"
  done
done
