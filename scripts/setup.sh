#!/usr/bin/env bash
# Installs everything aiw needs to build, run and test on a fresh Debian 12 machine.
# Usage: scripts/setup.sh            (run as root, or with sudo available)
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends \
  build-essential cmake ninja-build pkg-config git ca-certificates \
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools spirv-tools \
  libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev catch2 libcli11-dev libeigen3-dev \
  libmeshoptimizer-dev python3 \
  libcpp-httplib-dev libhiredis-dev redis-server \
  chromium \
  clang-14 libfuzzer-14-dev clang-format-14
# (the service: cpp-httplib for HTTP, hiredis and redis-server for the Redis mode and its tests;
#  chromium: the web page's test drives it headless; clang-14 and libFuzzer: scripts/fuzz_smoke.sh, fuzz/;
#  clang-format-14: the clang_format test, tools/check_format.sh)
# Node.js and npm run the Khronos glTF validator in the tests; the machine image usually has them.
if ! command -v npm >/dev/null 2>&1; then
  $SUDO apt-get install -y --no-install-recommends nodejs npm
fi
# From npm, each pinned to one version in tools/package.json: the Khronos glTF validator (used by the tests),
# playwright-core (drives Debian's chromium in the page test, tests/web/) and three (the source of the files
# vendored into web/vendor/three, checked by the web_vendor test). None has dependencies of its own.
here="$(cd "$(dirname "$0")/.." && pwd)"
need_npm=0
for pkg in gltf-validator playwright-core three; do
  want="$(node -e "console.log(require('$here/tools/package.json').dependencies['$pkg'])")"
  have="$(node -e "try{console.log(require('$here/tools/node_modules/$pkg/package.json').version)}catch(e){}")"
  if [ "$want" != "$have" ]; then need_npm=1; fi
done
if [ "$need_npm" = 1 ]; then
  (cd "$here/tools" && npm install --no-audit --no-fund --no-package-lock --silent)
fi
