#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine, builds aiw and binds the bundled example character.
# Writes out/CesiumMan.bound.glb and out/CesiumMan.report.json, then scores the new weights against the
# artist's. Usage: scripts/example.sh   (set AIW_SKIP_SETUP=1 to skip the package install)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
if [ "${AIW_SKIP_SETUP:-0}" != "1" ]; then bash scripts/setup.sh; fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target aiw
mkdir -p out
./build/aiw bind data/rigged/khronos-CesiumMan/CesiumMan.glb -o out/CesiumMan.bound.glb --report out/CesiumMan.report.json
./build/aiw compare data/rigged/khronos-CesiumMan/CesiumMan.glb out/CesiumMan.bound.glb
