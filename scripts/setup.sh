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
  libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev catch2 libcli11-dev
# Node.js and npm run the Khronos glTF validator in the tests; the machine image usually has them.
if ! command -v npm >/dev/null 2>&1; then
  $SUDO apt-get install -y --no-install-recommends nodejs npm
fi
# The Khronos glTF validator (used by the tests) comes from npm, installed into the repo's tools/.
here="$(cd "$(dirname "$0")/.." && pwd)"
if [ ! -x "$here/tools/node_modules/.bin/gltf_validator" ] && [ ! -f "$here/tools/node_modules/gltf-validator/package.json" ]; then
  mkdir -p "$here/tools"
  (cd "$here/tools" && npm install --no-audit --no-fund --silent gltf-validator@2 >/dev/null)
fi
