#!/usr/bin/env bash
# The GPU benchmark in one call, for a machine with a Vulkan GPU (NVIDIA) that has a C++20 compiler,
# cmake and ninja but no network and none of aiw's libraries. Prepare first, here, with
# benchmarks/device_prepare.sh (packages into .device/debs), then on the device machine:
#     bash benchmarks/device_check.sh          (with the device tool: carry [".device"])
# It unpacks the packages under /tmp/aiw-root (never into /), builds aiw_bench there, prints the
# Vulkan devices it sees and runs aiw_bench on both paths at 256, 384 and 1024 (CesiumMan, Fox),
# writing $OUT/bench.md (its first line names the Vulkan device), $OUT/bench.json, $OUT/device.txt
# (aiw version) and $OUT/log.txt ($OUT defaults to ./out).
# Tested end to end on lavapipe: AIW_DEVICE_CHECK_RES and AIW_DEVICE_CHECK_RUNS override the sizes.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${OUT:-$here/out}"
mkdir -p "$out"
exec > >(tee "$out/log.txt") 2>&1
root=/tmp/aiw-root
if [ -d "$here/.device/debs" ]; then
  mkdir -p "$root"
  for f in "$here"/.device/debs/*.deb; do dpkg -x "$f" "$root"; done
  export PATH="$root/usr/bin:$PATH"
  export LD_LIBRARY_PATH="$root/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  export VK_LAYER_PATH="$root/usr/share/vulkan/explicit_layer.d"
  prefix="-DCMAKE_PREFIX_PATH=$root/usr"
else
  echo "device_check: no .device/debs (run benchmarks/device_prepare.sh and carry .device); using the system's packages"
  prefix=""
fi
# The NVIDIA driver's ICD, where the device image keeps it (see the device tool's README).
nv=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$nv" ]; then export VK_DRIVER_FILES="$nv" VK_ICD_FILENAMES="$nv"; fi
build=/tmp/aiw-device-build
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAIW_BUILD_TESTS=OFF $prefix
cmake --build "$build" --target aiw_bench aiw -j "$(nproc)"
"$build/aiw" --version | tee "$out/device.txt"
res="${AIW_DEVICE_CHECK_RES:-256,384,1024}"
runs="${AIW_DEVICE_CHECK_RUNS:-3}"
"$build/aiw_bench" --runs "$runs" --resolutions "$res" --device both --json "$out/bench.json" \
  "$here/data/rigged/khronos-CesiumMan/CesiumMan.glb" "$here/data/rigged/khronos-Fox/Fox.glb" | tee "$out/bench.md"
echo "device_check: done; results in $out"
