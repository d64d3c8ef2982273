#!/usr/bin/env bash
# The CPU backend's thread pool against OpenMP (docs/architecture.md, "Own code or a packaged
# library"): the same runs on two builds, three interleaved repeats, alone and two at once.
#   cmake -S . -B build_omp -DSTINR_OPENMP=ON && cmake --build build_omp --target stinr
#   tools/bench/threads_ab.sh build/bin/stinr build_omp/bin/stinr
# Prints one line per run (A: the first build, B: the second) and whether their outputs match.
set -u
A=$(realpath "$1"); B=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
$A simulate --scene hand --frames 12 --size 72 96 --photons 50 --seed 1 --out sim >/dev/null 2>&1
step() { $1 bench step --preset $2 --size $3 $4 --device cpu --steps $5 --json 2>/dev/null; }
ms() { /usr/bin/python3 -c "import json,sys; print('%.3f' % (json.load(open(sys.argv[1]))['seconds_per_step'] * 1e3))" "$1"; }
for rep in 1 2 3; do
  for v in A B; do
    S=${!v}
    /usr/bin/time -f %e -o t.txt $S reconstruct --psf sim/psf.png --meas sim/meas --method fista --iters 200 --tv 3e-3 --device cpu --out f_$v$rep >/dev/null 2>&1
    echo "$v fista_72x96x12_200it_s $(cat t.txt)"
    /usr/bin/time -f %e -o t.txt $S reconstruct --psf sim/psf.png --meas sim/meas --method inr --preset fast --iters 300 --motion on --device cpu --out i_$v$rep >/dev/null 2>&1
    echo "$v inr_fast_300_s $(cat t.txt)"
    step $S fast 72 96 20 >s.json && echo "$v step_fast_ms $(ms s.json)"
    step $S paper 64 64 5 >s.json && echo "$v step_paper_ms $(ms s.json)"
  done
done
for f in frame_000.png frame_011.png; do cmp -s f_A1/$f f_B1/$f && cmp -s i_A1/$f i_B1/$f && echo "same bits: $f" || echo "DIFFER: $f"; done
cmp -s i_A1/parameters.f32 i_B1/parameters.f32 && echo "same bits: parameters.f32" || echo "DIFFER: parameters.f32"
# Loaded: two runs at once (as ctest --parallel 2 runs tests), each with its 2 threads.
for rep in 1 2 3; do
  for v in A B; do
    S=${!v}
    step $S fast 72 96 20 >l1.json & step $S fast 72 96 20 >l2.json & wait
    echo "$v loaded_step_fast_ms $(ms l1.json) $(ms l2.json)"
  done
done
