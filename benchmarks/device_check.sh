#!/usr/bin/env bash
# The GPU benchmark in one call, for a machine with a Vulkan GPU (NVIDIA) that has a C++20 compiler,
# cmake and ninja but no network and none of aiw's libraries. Prepare first, here, with
# benchmarks/device_prepare.sh (packages into .device/debs), then on the device machine:
#     bash benchmarks/device_check.sh          (with the device tool: carry [".device"])
# It unpacks the packages under /tmp/aiw-root (never into /), uses the aiw_bench that
# device_prepare.sh built (or builds it there when that one cannot run or is of another commit) and
# runs aiw_bench on both paths:
#   1. CesiumMan and Fox (GVB) at 256, 384, 768 and 1024  -> $OUT/bench.md, $OUT/bench.json
#   2. the shoulder with its anatomy (AIW) at 256 and 512 -> $OUT/bench-aiw.md, $OUT/bench-aiw.json
#   3. the 49-joint Farmer at 384 and 512, every bone (--candidates 0) and the default K nearest
#      (--candidates auto: K = 4) -> $OUT/bench-k0.*, bench-kauto.*, and bench-k.md (the two side by side)
# plus $OUT/device.txt (aiw version, Vulkan devices) and $OUT/log.txt ($OUT defaults to ./out). Each
# part writes its files as soon as it ends, so a run cut short keeps what finished.
# Tested end to end on lavapipe: AIW_DEVICE_CHECK_RES, AIW_DEVICE_CHECK_AIW_RES, AIW_DEVICE_CHECK_K_RES and
# AIW_DEVICE_CHECK_RUNS override the sizes and runs.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${OUT:-$here/out}"
mkdir -p "$out"
exec > >(tee "$out/log.txt") 2>&1
start=$(date +%s)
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
for nv in /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json /usr/share/vulkan/icd.d/nvidia_icd.json \
          /etc/vulkan/icd.d/nvidia_icd.json; do
  if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$nv" ]; then export VK_DRIVER_FILES="$nv" VK_ICD_FILENAMES="$nv"; fi
done
echo "device_check: VK_DRIVER_FILES=${VK_DRIVER_FILES:-<loader default>}"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv 2>/dev/null || true
# The binaries device_prepare.sh built, when they run on this machine and were built from these very
# sources (benchmarks/source_hash.sh); else build (AIW_DEVICE_CHECK_BUILD=1 forces the build).
bin="$here/.device/bin"
if [ "${AIW_DEVICE_CHECK_BUILD:-0}" != "1" ] && [ -x "$bin/aiw_bench" ] \
   && [ "$(cat "$bin/SOURCES" 2>/dev/null)" = "$(bash "$here/benchmarks/source_hash.sh")" ] \
   && "$bin/aiw_bench" --help >/dev/null 2>&1 && "$bin/aiw" --version >/dev/null 2>&1; then
  build="$bin"
  echo "device_check: using the binaries device_prepare.sh built from these sources"
else
  build=/tmp/aiw-device-build
  cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAIW_BUILD_TESTS=OFF $prefix
  cmake --build "$build" --target aiw_bench aiw -j "$(nproc)"
  echo "device_check: built in $(( $(date +%s) - start )) s"
fi
"$build/aiw" --version | tee "$out/device.txt"
runs="${AIW_DEVICE_CHECK_RUNS:-3}"
"$build/aiw_bench" --runs "$runs" --resolutions "${AIW_DEVICE_CHECK_RES:-256,384,768,1024}" --device both \
  --json "$out/bench.json" --markdown "$out/bench.md" \
  "$here/data/rigged/khronos-CesiumMan/CesiumMan.glb" "$here/data/rigged/khronos-Fox/Fox.glb" >/dev/null
head -5 "$out/bench.md" | tee -a "$out/device.txt"
echo "device_check: GVB part done at $(( $(date +%s) - start )) s"
"$build/aiw_bench" --runs "$runs" --resolutions "${AIW_DEVICE_CHECK_AIW_RES:-256,512}" --device both \
  --json "$out/bench-aiw.json" --markdown "$out/bench-aiw.md" \
  --anatomy "$here/examples/shoulder/shoulder.anatomy.json" "$here/examples/shoulder/shoulder.glb" >/dev/null
echo "device_check: AIW part done at $(( $(date +%s) - start )) s"
# 3. The K nearest bones (--candidates, issue #12 item 2) against every bone's field, on the 49-joint
#    humanoid, on both paths (the Vulkan K-nearest kernel: src/gpu/nearest_bones_gpu.hpp).
for k in 0 auto; do
  "$build/aiw_bench" --runs "$runs" --resolutions "${AIW_DEVICE_CHECK_K_RES:-384,512}" --device both --candidates "$k" \
    --json "$out/bench-k$k.json" --markdown "$out/bench-k$k.md" \
    "$here/data/rigged/quaternius-MenFarmer/Farmer.glb" >/dev/null
done
"$build/aiw_bench" --compare "$out/bench-k0.json" "$out/bench-kauto.json" --markdown "$out/bench-k.md" >/dev/null
cat "$out/bench.md" "$out/bench-aiw.md" "$out/bench-k.md"
echo "device_check: done in $(( $(date +%s) - start )) s; results in $out"
