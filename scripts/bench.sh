#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine, builds aiw_bench and reproduces the benchmark record
# (benchmarks/RESULTS.md): every stage on the CPU reference and on the Vulkan device (lavapipe where
# there is no GPU) at 64, 128, 256 and 384 on the six bundled rigged models (GVB) and on the bundled
# shoulder with its anatomy (AIW); median of 3 runs after a warm-up. Writes out/bench/bench.md and
# bench.json. Usage: scripts/bench.sh [RESOLUTIONS] [RUNS]   (defaults 64,128,256,384 and 3;
# AIW_SKIP_SETUP=1 skips the package install). About 4 minutes on 2 cores after the build.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
res="${1:-64,128,256,384}"
runs="${2:-3}"
if [ "${AIW_SKIP_SETUP:-0}" != "1" ]; then bash scripts/setup.sh; fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target aiw_bench
# lavapipe, Mesa's CPU Vulkan device, is the Vulkan device of every machine without a GPU
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] && ! ls /usr/share/vulkan/icd.d/ | grep -qv lvp; then
  export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
fi
mkdir -p out/bench
./build/aiw_bench --runs "$runs" --resolutions "$res" --device both \
  --json out/bench/bench.json --markdown out/bench/bench.md \
  data/rigged/khronos-RiggedSimple/RiggedSimple.glb data/rigged/khronos-SimpleSkin/SimpleSkin.gltf \
  data/rigged/khronos-RiggedFigure/RiggedFigure.glb data/rigged/khronos-CesiumMan/CesiumMan.glb \
  data/rigged/khronos-Fox/Fox.glb data/rigged/threejs-RobotExpressive/RobotExpressive.glb \
  --anatomy examples/shoulder/shoulder.anatomy.json examples/shoulder/shoulder.glb >/dev/null
echo "bench: done; see out/bench/bench.md (and bench.json)"
