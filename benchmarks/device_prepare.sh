#!/usr/bin/env bash
# Run HERE (a Debian 12 machine with network to Debian's archive) before benchmarks/device_check.sh.
# Fills .device/ (ignored by git), which the device tool carries to a GPU machine that has no network:
#   .device/debs/  the Debian packages that building aiw needs (so the device can build it), and
#   .device/bin/   aiw_bench and aiw built here in Release (they need only glibc >= 2.34 and libstdc++
#                  >= GCC 11, and open the Vulkan loader at run time), so that device_check.sh can skip
#                  the build and spend the device's minutes on the benchmark.
# Name `.device` in the device tool's `carry`.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$here/.device/debs" "$here/.device/bin" /tmp/aiw-apt/partial
grep -qx '/.device/' "$here/.git/info/exclude" 2>/dev/null || echo '/.device/' >> "$here/.git/info/exclude"
o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/aiw-apt'
apt-get $o update -qq
(cd "$here/.device/debs" && apt-get $o download -qq glslang-tools libvulkan1 libvulkan-dev vulkan-validationlayers \
  libglm-dev libtinygltf-dev nlohmann-json3-dev libcli11-dev libstb-dev)
cmake -S "$here" -B "$here/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" --target aiw_bench aiw -j "$(nproc)"
cp "$here/build/aiw_bench" "$here/build/aiw" "$here/.device/bin/"
bash "$here/benchmarks/source_hash.sh" > "$here/.device/bin/SOURCES"  # device_check.sh compares it
ls -1 "$here/.device/debs" "$here/.device/bin"
