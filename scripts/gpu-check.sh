#!/usr/bin/env bash
# The GPU check, on a machine with an NVIDIA GPU and its driver (prepared here by
# scripts/gpu-prepare.sh; carry .gpu): what the Vulkan driver offers, the kernel check on the GPU,
# and the benchmarks, as JSON in OUT_DIR, in under 7 minutes (time limits: 6 min 55 s).
#   bash scripts/gpu-check.sh OUT_DIR
# Needs: the Vulkan loader (libvulkan.so.1; unpacked from .gpu/debs when missing) and the NVIDIA
# driver's ICD file, found in the usual places or named by VK_DRIVER_FILES.
# Writes 8 files (the device tool brings back at most 8): summary.txt (the GPU, driver, ICD, how
# stinr ran, each step's exit code, seconds and last lines of stderr), info.json, selftest.json
# (kernels exact or within their device bound), bench_conv.json, bench_step_128.json,
# bench_step_256.json (the paper preset), bench_step_fast_128.json, bench_step_fast_256.json, bench_recon.json, bench_kernels.json (fractions of the GPU's measured peak).
set -u
out=${1:?usage: gpu-check.sh OUT_DIR}
mkdir -p "$out"
cd "$(dirname "$0")/.."
bin=.gpu/bin
[ -x $bin/stinr ] || bin=build/bin
# Libraries the machine lacks come from the prepared packages, unpacked into .gpu/root (never
# over /). With a C library older than Debian 12's (2.36) the binaries run under the unpacked
# loader and C library; otherwise the machine's own, with the unpacked libraries after
# stinr's own folder on LD_LIBRARY_PATH.
if [ -d .gpu/debs ] && [ ! -d .gpu/root ]; then
  mkdir -p .gpu/root
  for d in .gpu/debs/*.deb; do dpkg -x "$d" .gpu/root 2>/dev/null || true; done
fi
export STINR_VULKAN_PLUGIN="$PWD/$bin/libstinr_vulkan.so"
S="$PWD/$bin/stinr"
libc=$(ldd --version 2>/dev/null | head -1 | grep -oE '[0-9]+\.[0-9]+$' || echo 0)
if [ -x .gpu/root/lib64/ld-linux-x86-64.so.2 ] && [ "$(printf '%s\n2.36\n' "$libc" | sort -V | head -1)" != 2.36 ]; then
  private="$PWD/$bin:$PWD/.gpu/root/lib/x86_64-linux-gnu:$PWD/.gpu/root/usr/lib/x86_64-linux-gnu"
  S="$PWD/.gpu/root/lib64/ld-linux-x86-64.so.2 --library-path $private $PWD/$bin/stinr"
  # the driver's own libraries (libnvidia-*) are found through the machine's ld.so.conf dirs
  export LD_LIBRARY_PATH="$private:$(sed -n 's/^\(\/.*\)$/\1/p' /etc/ld.so.conf.d/*.conf 2>/dev/null | tr '\n' ':')"
else
  export LD_LIBRARY_PATH="$PWD/$bin:$PWD/.gpu/root/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
if [ -z "${VK_DRIVER_FILES:-}" ]; then
  for f in /usr/share/vulkan/icd.d/nvidia_icd.json /etc/vulkan/icd.d/nvidia_icd.json \
           /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json; do
    [ -f "$f" ] && export VK_DRIVER_FILES=$f && break
  done
fi
{
  echo "date: $(date -u)"
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>&1 | head -3
  echo "VK_DRIVER_FILES=${VK_DRIVER_FILES:-(not found)}"
  echo "C library: $libc; stinr runs as: $S"
  echo "LD_LIBRARY_PATH=$LD_LIBRARY_PATH"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2) x $(nproc)"
  echo "--- ldd"
  $S info >/dev/null 2>&1 && echo "stinr starts" || echo "stinr does not start: $($S info 2>&1 | head -3)"
} >"$out/summary.txt" 2>&1
step() {  # step NAME SECONDS ARGS...: stinr ARGS, stdout to NAME.json, stderr's end into summary.txt
  local name=$1 limit=$2
  shift 2
  local t0=$SECONDS err
  err=$(mktemp)
  timeout "$limit" $S "$@" >"$out/$name.json" 2>"$err"
  echo "--- $name: exit $? in $((SECONDS - t0)) s" | tee -a "$out/summary.txt"
  tail -n 4 "$err" | cut -c1-300 >>"$out/summary.txt"
  rm -f "$err"
}
step info 30 info --json --device vulkan
step selftest 85 selftest --json --backend vulkan
step bench_conv 40 bench conv --json --device vulkan
step bench_step_128 40 bench step --json --preset paper --size 128 128 --steps 3 --device vulkan
step bench_step_256 40 bench step --json --preset paper --size 256 256 --steps 3 --device vulkan
step bench_step_fast_128 25 bench step --json --preset fast --size 128 128 --steps 5 --device vulkan
step bench_step_fast_256 25 bench step --json --preset fast --size 256 256 --steps 5 --device vulkan
# fp16 storage beside fp32 (docs/inr.md, "Half-precision storage"): what halves buy on a GPU.
step bench_step_128_fp16 25 bench step --json --preset paper --size 128 128 --steps 3 --device vulkan --precision fp16
step bench_step_fast_256_fp16 15 bench step --json --preset fast --size 256 256 --steps 5 --device vulkan --precision fp16
step bench_recon 40 bench recon --json --device vulkan
step bench_kernels 50 bench kernels --json --device vulkan
