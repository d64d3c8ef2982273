#!/usr/bin/env bash
# Installs as a user would and runs from elsewhere: `pip install .` into a fresh venv (Debian's
# setuptools and wheel, no network, this build folder's libraries), then `import stinr` and a
# reconstruction from another folder; the CLI by `cmake --install` into a prefix that is then
# moved. Both find their libraries and the Vulkan plugin by relative RUNPATH.
#   test_install.sh SOURCE_DIR BUILD_DIR TMPDIR
set -u
SRC=$1 B=$2 T=$3
rm -rf "$T" && mkdir -p "$T" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
/usr/bin/python3 -m venv --system-site-packages "$T/venv" || fail "venv (python3-venv)"
(cd "$SRC" && STINR_BUILD_DIR="$B" "$T/venv/bin/python" -m pip install --no-build-isolation --no-deps --no-index -q . \
  >"$T/pip.log" 2>&1) || fail "pip install: $(tail -5 "$T/pip.log")"
want=$("$B/bin/stinr" --version | awk '{print $2}')
cd "$T" && "$T/venv/bin/python" - "$T/venv" "$want" <<'PY' || fail "the installed module"
import os, sys
import numpy as np
import stinr
venv, want = sys.argv[1], sys.argv[2]
assert stinr.__file__.startswith(venv), stinr.__file__  # the installed one, not the build tree's
assert stinr.__version__ == want, (stinr.__version__, want)
s = stinr.simulate(scene="hand", frames=2, size=(32, 32), photons=200, device="cpu")
r = stinr.reconstruct(s["psf"], s["meas"], method="fista", iters=10, device="cpu", progress=False)
assert r.shape == (2, 32, 32, 1) and np.isfinite(r).all()
assert stinr.devices()[-1]["name"] == "cpu"
PY
so=$(ls "$T"/venv/lib/python3*/site-packages/stinr*.so)
readelf -d "$so" | grep -q 'RUNPATH.*\[\$ORIGIN/stinr.libs\]' || fail "module RUNPATH: $(readelf -d "$so" | grep -i path)"
# The CLI: installed, the prefix moved, still runs and finds its plugin.
cmake --install "$B" --prefix "$T/prefix" >"$T/install.log" 2>&1 || fail "cmake --install: $(tail -3 "$T/install.log")"
mv "$T/prefix" "$T/moved"
"$T/moved/bin/stinr" --version | grep -q "^stinr $want" || fail "installed stinr --version"
"$T/moved/bin/stinr" info --json >"$T/info.json" 2>/dev/null || fail "installed stinr info"
readelf -d "$T/moved/bin/stinr" | grep -q 'RUNPATH.*\[\$ORIGIN/../lib\]' || fail "stinr RUNPATH"
echo "test_install: passed"
