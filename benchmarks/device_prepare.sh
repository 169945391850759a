#!/usr/bin/env bash
# Run HERE (a Debian 12 machine with network to Debian's archive) before benchmarks/device_check.sh:
# downloads the Debian packages that building aiw needs into .device/debs/ (ignored by git), so that
# they can travel to a GPU machine that has a compiler, cmake and ninja but no network and none of
# these libraries. Name `.device` in the device tool's `carry`.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$here/.device/debs" /tmp/aiw-apt/partial
grep -qx '/.device/' "$here/.git/info/exclude" 2>/dev/null || echo '/.device/' >> "$here/.git/info/exclude"
o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/aiw-apt'
apt-get $o update -qq
cd "$here/.device/debs"
apt-get $o download -qq glslang-tools libvulkan1 libvulkan-dev vulkan-validationlayers libglm-dev libtinygltf-dev \
  nlohmann-json3-dev libcli11-dev libstb-dev
ls -1 "$here/.device/debs"
