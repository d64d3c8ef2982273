#!/usr/bin/env bash
# Prepares a GPU check (scripts/gpu-check.sh) on this machine, before a GPU machine is lent:
# builds stinr, copies the binaries to .gpu/bin, and downloads into .gpu/debs the Debian
# packages of every shared library they load that a bare GPU machine may lack (the Vulkan
# loader, libtiff, libpng and theirs). Both folders are git-ignored (.gitignore); carry
# ".gpu" to the GPU machine and run: bash scripts/gpu-check.sh OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
rm -rf .gpu && mkdir -p .gpu/bin .gpu/debs
cp build/bin/stinr build/bin/libstinr_core.so build/bin/libstinr_vulkan.so .gpu/bin/
# The packages that own the libraries the binaries load (libc6 and libstdc++6 included: a GPU
# machine with an older C library can use these, unpacked beside the binaries).
pkgs=$(for f in .gpu/bin/*; do ldd "$f"; done | awk '$3 ~ /^\// {print $3}' | grep -v "^$PWD/" | sort -u |
       while read -r l; do dpkg -S "$(readlink -f "$l")" 2>/dev/null || dpkg -S "$l" 2>/dev/null || true; done |
       cut -d: -f1 | sort -u)
o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/stinr-apt-lists'
mkdir -p /tmp/stinr-apt-lists/partial
apt-get $o update -qq
(cd .gpu/debs && apt-get $o download $pkgs >/dev/null)
echo "gpu-prepare: .gpu/bin ($(du -sh .gpu/bin | cut -f1)), .gpu/debs: $(ls .gpu/debs | wc -l) packages ($(du -sh .gpu/debs | cut -f1)): $pkgs" | tr '\n' ' '
echo
