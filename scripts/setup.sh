#!/usr/bin/env bash
# Installs stinr's Debian 12 packages (when any is missing), then configures and builds.
# Used by scripts/demo.sh and scripts/test.sh; safe to run again (only rebuilds what changed).
#   BUILD_DIR   build folder (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  g++ make cmake pkg-config                      # toolchain
  mesa-vulkan-drivers libvulkan-dev vulkan-validationlayers  # lavapipe, loader, validation
  glslang-tools glslang-dev spirv-tools libvkfft-dev         # shaders and VkFFT
  libtiff-dev libpng-dev zlib1g-dev libstb-dev libcli11-dev doctest-dev  # zlib: checkpoint checksums
  libcairo2-dev fonts-dejavu-core                # plots (loss.png, trajectories.png, bench plots)
  pybind11-dev python3-dev python3-numpy         # the Python module and its tests
  python3-venv python3-pip python3-setuptools python3-wheel  # pip install . (tests/python/test_install.sh)
  python3-tifffile                               # an independent TIFF writer for the tests
  ffmpeg                                         # reconstruct --video
  munge slurmctld slurmd slurm-client            # a one-node Slurm for tests/cli/slurm.sh (stinr slurm)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: run as root, or first: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)"
