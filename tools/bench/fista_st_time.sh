#!/usr/bin/env bash
# The time of space-time TV against FISTA-TV frame by frame on one case, and PyTorch's plain
# FISTA-ST (tools/torch_reference/fista_st_torch.py) in the same session, at the same threads
# (docs/space_time.md, "Time"; docs/benchmarks.md). Each run is a whole `stinr reconstruct` at
# fixed weights (no weight choice), 200 iterations, the CPU backend; the runs interleave and
# the medians are printed.
#   tools/bench/fista_st_time.sh STINR CASE [REPEATS] [THREADS]
# CASE: a folder as `stinr bench scenes --export` writes one (psf.png, meas/, gt/).
set -eu
S=$1
C=$2
N=${3:-5}
T=${4:-2}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ -f "$C/psf.png" ] && [ -d "$C/meas" ] || { echo "$C: not an exported case (psf.png, meas/)" >&2; exit 2; }
run() {  # NAME ARGS...: one reconstruct; its wall seconds appended to tmp/NAME
  local name=$1
  shift
  local s e
  s=$(date +%s.%N)
  STINR_THREADS=$T "$S" reconstruct --psf "$C/psf.png" --meas "$C/meas" --device cpu --out "$tmp/out_$name" --force \
    --iters 200 "$@" >/dev/null 2>"$tmp/err_$name" || { echo "$name failed: $(tail -1 "$tmp/err_$name")" >&2; exit 1; }
  e=$(date +%s.%N)
  awk -v s="$s" -v e="$e" 'BEGIN { printf "%.3f\n", e - s }' >>"$tmp/$name"
}
median() { sort -g "$1" | awk '{ v[NR] = $1 } END { m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "%.2f s (%s to %s, %d runs)", m, v[1], v[NR], NR }'; }
for i in $(seq "$N"); do
  run fista --method fista --tv 1e-3
  run fista_st --method fista-st --tv 1e-3 --tv-time 0.5
done
torch=""
if /usr/bin/python3 -c "import torch" 2>/dev/null; then
  torch=$(PYTHONPATH="$(dirname "$S")/../python" /usr/bin/python3 "$here/../torch_reference/fista_st_torch.py" --case "$C" \
    --tv 1e-3 --tv-time 0.5 --repeats "$N" --threads "$T" 2>&1 | tail -1)
fi
cpu=$(grep -m1 "model name" /proc/cpuinfo | sed 's/.*: //')
echo "case $C, $T thread(s), $cpu"
echo "fista (frame by frame, one weight): $(median "$tmp/fista")"
echo "fista-st (space-time TV):           $(median "$tmp/fista_st")"
awk -v a="$(sort -g "$tmp/fista_st" | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')" \
    -v b="$(sort -g "$tmp/fista" | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')" \
    'BEGIN { printf "fista-st / fista: %.2fx\n", a / b }'
[ -n "$torch" ] && echo "PyTorch FISTA-ST: $torch" || echo "PyTorch FISTA-ST: not run (no python3-torch)"
