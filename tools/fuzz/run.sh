#!/usr/bin/env bash
# Runs the libFuzzer targets the build's stinr_fuzzers target made (tools/fuzz/CMakeLists.txt,
# built with clang: fuzzer + AddressSanitizer, in BUILD_DIR/fuzz/build/bin; scripts/test.sh
# builds it), each from a seed corpus this script
# writes, with a fresh working corpus every time, in two passes: a quarter of RUNS inputs with
# -seed=1 (deterministic: the same inputs every run, however busy the machine), then up to the
# rest of RUNS with -seed=2 for at most FUZZ_SECONDS (default 120) a target, so a busy machine
# runs fewer inputs and the verdict never waits on speed. Inputs up to 64 KiB:
#   fuzz_loaders  PNG, TIFF/DNG and .npy through read_image (the loaders compiled with clang);
#   fuzz_options  command lines and config files through the whole CLI (tools/stinr compiled
#                 with clang, linked against BUILD_DIR's libstinr_core.so);
#   fuzz_checkpoint  checkpoint files through the resume reader (the same build).
# Skips (exit 0, says so) when they were not built (clang++ not installed when stinr was built).
#   tools/fuzz/run.sh BUILD_DIR [RUNS] [TARGETS...]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
runs=${2:-20000}
shift $(( $# > 2 ? 2 : $# ))
targets=${*:-fuzz_loaders fuzz_options fuzz_checkpoint}
out=$build/fuzz
bin=$out/build/bin
passed=0 failed=0
for t in $targets; do
  if [ ! -x "$bin/$t" ]; then
    if command -v clang++ >/dev/null; then
      echo "fuzz: $bin/$t not built: cmake --build $build --target stinr_fuzzers (scripts/test.sh does)"; exit 1
    fi
    echo "fuzz: $t: clang++ not installed when stinr was built, skipped (apt-get install clang, then build again)"
    continue
  fi
  rm -rf "$out/$t.corpus" "$out/$t.seeds" "$out/$t.work"
  mkdir -p "$out/$t.corpus" "$out/$t.seeds" "$out/$t.work"
  /usr/bin/python3 "$root/tools/fuzz/seeds.py" "${t#fuzz_}" "$out/$t.seeds"
  # New inputs go to the first folder (emptied above); the seeds are read from the second.
  fuzz() {  # SEED RUNS [libFuzzer flags]: one pass, its log appended to t.log
    local seed=$1 n=$2
    shift 2
    (cd "$out/$t.work" && ASAN_OPTIONS=detect_leaks=0 "$bin/$t" -seed="$seed" -runs="$n" -max_len=65536 -rss_limit_mb=1024 \
        -timeout=20 -close_fd_mask=3 -artifact_prefix="$out/$t." "$@" "$out/$t.corpus" "$out/$t.seeds") 2>>"$out/$t.log"
  }
  first=$(( runs / 4 ))
  : >"$out/$t.log"
  if fuzz 1 "$first" && fuzz 2 $(( runs - first )) -max_total_time="${FUZZ_SECONDS:-120}"; then
    done_runs=$(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$out/$t.log" | tr '\n' ',' | sed 's/,$//; s/,/, then /')
    echo "fuzz: $t: no finding ($done_runs; inputs up to 64 KiB)"
    passed=$((passed + 1))
  else
    tail -40 "$out/$t.log"; echo "fuzz: $t: finding above; the input is $out/$t.crash-* (or .oom-/.timeout-)"
    failed=$((failed + 1))
  fi
done
echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
