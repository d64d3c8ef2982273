#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (fuzzer + AddressSanitizer) and runs each from a seed
# corpus this script writes, with a fresh working corpus every time, in two passes: a quarter of
# RUNS inputs with -seed=1 (deterministic: the same inputs every run, however busy the machine),
# then up to the rest of RUNS with -seed=2 for at most FUZZ_SECONDS (default 120) a target, so a
# busy machine runs fewer inputs and the verdict never waits on speed. Inputs up to 64 KiB:
#   fuzz_loaders  PNG, TIFF/DNG and .npy through read_image (the loaders compiled with clang);
#   fuzz_options  command lines and config files through the whole CLI (tools/stinr compiled
#                 with clang, linked against BUILD_DIR's libstinr_core.so);
#   fuzz_checkpoint  checkpoint files through the resume reader (the same build).
# Skips (exit 0, says so) when clang++ is not installed.
#   tools/fuzz/run.sh BUILD_DIR [RUNS] [TARGETS...]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
runs=${2:-20000}
shift $(( $# > 2 ? 2 : $# ))
targets=${*:-fuzz_loaders fuzz_options fuzz_checkpoint}
out=$build/fuzz
if ! command -v clang++ >/dev/null; then echo "fuzz: clang++ not installed, skipped"; echo "0 passed, 0 failed"; exit 0; fi
src="$root/src"
cxx=(clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address -I"$src")
mkdir -p "$out"
passed=0 failed=0
for t in $targets; do
  rm -rf "$out/$t.corpus" "$out/$t.seeds" "$out/$t.work"
  mkdir -p "$out/$t.corpus" "$out/$t.seeds" "$out/$t.work"
  case $t in
    fuzz_loaders)
      "${cxx[@]}" "$root/tools/fuzz/fuzz_loaders.cpp" "$src/io/image_io.cpp" "$src/io/png_read.cpp" "$src/io/png_write.cpp" \
        "$src/io/tiff_read.cpp" "$src/io/npy.cpp" "$src/io/video_read.cpp" "$src/io/subprocess.cpp" "$src/io/safe_output.cpp" "$src/core/video.cpp" "$src/core/json.cpp" "$src/io/durable_file.cpp" -ltiff -lpng -lz -o "$out/$t"
      /usr/bin/python3 "$root/tools/fuzz/seeds.py" loaders "$out/$t.seeds" ;;
    fuzz_options|fuzz_checkpoint)
      [ -f "$build/bin/libstinr_core.so" ] || { echo "fuzz: $build/bin/libstinr_core.so not built"; exit 1; }
      export obj="$out/obj"
      if [ -z "${cli_objects_built:-}" ]; then  # tools/stinr once per run of this script, for both targets
        rm -rf "$obj" && mkdir -p "$obj"
        ls "$root"/tools/stinr/*.cpp | grep -v '/main\.cpp$' |
          xargs -P "$(nproc)" -I{} sh -c '"$@" -c "$0" -o "$obj/$(basename "$0" .cpp).o"' {} "${cxx[@]}" -I"$root/tools/stinr"
        # The checkpoint reader lives in the library (src/run): compiled here too, so it is instrumented.
        "${cxx[@]}" -c "$src/run/checkpoint_file.cpp" -o "$obj/run_checkpoint_file.o"
        cli_objects_built=1
      fi
      "${cxx[@]}" -I"$root/tools/stinr" -c "$root/tools/fuzz/$t.cpp" -o "$out/$t.o"
      "${cxx[@]}" "$obj"/*.o "$out/$t.o" -L"$build/bin" -lstinr_core -Wl,-rpath,"$build/bin" -ldl -o "$out/$t"
      /usr/bin/python3 "$root/tools/fuzz/seeds.py" "${t#fuzz_}" "$out/$t.seeds" ;;
    *) echo "fuzz: unknown target $t"; exit 2 ;;
  esac
  # New inputs go to the first folder (emptied above); the seeds are read from the second.
  fuzz() {  # SEED RUNS [libFuzzer flags]: one pass, its log appended to t.log
    local seed=$1 n=$2
    shift 2
    (cd "$out/$t.work" && ASAN_OPTIONS=detect_leaks=0 "$out/$t" -seed="$seed" -runs="$n" -max_len=65536 -rss_limit_mb=1024 \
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
