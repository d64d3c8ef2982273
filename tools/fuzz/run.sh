#!/usr/bin/env bash
# Builds the loader fuzz target with clang (libFuzzer + AddressSanitizer) and runs it for a fixed
# number of runs from a seed corpus that this script makes (a valid .npy, PNG and TIFF each), so
# the run is deterministic (-seed=1). Skips (exit 0, says so) when clang++ is not installed.
#   tools/fuzz/run.sh BUILD_DIR [RUNS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$root/build}/fuzz
runs=${2:-20000}
if ! command -v clang++ >/dev/null; then echo "fuzz: clang++ not installed, skipped"; echo "0 passed, 0 failed"; exit 0; fi
mkdir -p "$out/corpus"
src="$root/src"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address -I"$src" "$root/tools/fuzz/fuzz_loaders.cpp" \
  "$src/io/image_io.cpp" "$src/io/png_read.cpp" "$src/io/png_write.cpp" "$src/io/tiff_read.cpp" "$src/io/npy.cpp" \
  "$src/io/safe_output.cpp" "$src/core/video.cpp" -ltiff -lpng -o "$out/fuzz_loaders"
# Seeds: the first byte picks the extension (0 .npy, 1 .png, 2 .tif).
/usr/bin/python3 - "$out/corpus" <<'PY'
import struct, sys, zlib
d = sys.argv[1]
h = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"
h += " " * ((64 - (10 + len(h) + 1) % 64) % 64) + "\n"
open(d + "/npy", "wb").write(b"\0" + b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h)) + h.encode() + struct.pack("<6f", *range(6)))
def chunk(t, b): return struct.pack(">I", len(b)) + t + b + struct.pack(">I", zlib.crc32(t + b))
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 3, 8, 0, 0, 0, 0)) + \
      chunk(b"IDAT", zlib.compress(b"".join(b"\0" + bytes([r * 40 + c for c in range(4)]) for r in range(3)))) + chunk(b"IEND", b"")
open(d + "/png", "wb").write(b"\1" + png)
w, hgt = 4, 3
pix = bytes(range(w * hgt))
entries = [(256, 3, 1, w), (257, 3, 1, hgt), (258, 3, 1, 8), (259, 3, 1, 1), (262, 3, 1, 1), (273, 4, 1, 8),
           (277, 3, 1, 1), (278, 3, 1, hgt), (279, 4, 1, len(pix))]
ifd_at = 8 + len(pix)
tif = b"II*\0" + struct.pack("<I", ifd_at) + pix + struct.pack("<H", len(entries))
for tag, typ, cnt, val in entries:
    tif += struct.pack("<HHI", tag, typ, cnt) + (struct.pack("<HH", val, 0) if typ == 3 else struct.pack("<I", val))
tif += struct.pack("<I", 0)
open(d + "/tif", "wb").write(b"\2" + tif)
PY
"$out/fuzz_loaders" -seed=1 -runs="$runs" -max_len=4096 -rss_limit_mb=1024 -timeout=10 "$out/corpus" 2>"$out/fuzz.log" \
  && { tail -2 "$out/fuzz.log"; echo "fuzz: $runs runs, no crash"; echo "1 passed, 0 failed"; } \
  || { tail -30 "$out/fuzz.log"; echo "0 passed, 1 failed"; exit 1; }
