#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine, builds aiw and runs the main job on the bundled
# example: the BodyParts3D shoulder (examples/shoulder), bound with anatomy (AIW) and without (GVB),
# measured through its raise_arm animation and pictured as in the seed's Figures 2 and 3.
# Writes into out/: shoulder.aiw.glb + .report.json, shoulder.gvb.glb + .report.json, measures.json and
# fig2-rest.png, fig2-gvb.png, fig2-aiw.png, fig3-aiw-back.png, scapula-weight-{gvb,aiw}.png.
# Usage: scripts/example.sh [RESOLUTION]   (default 256; set AIW_SKIP_SETUP=1 to skip the package install)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
res="${1:-256}"
if [ "${AIW_SKIP_SETUP:-0}" != "1" ]; then bash scripts/setup.sh; fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target aiw aiw_shoulder
E=examples/shoulder
mkdir -p out
./build/aiw bind $E/shoulder.glb -o out/shoulder.aiw.glb --resolution "$res" \
  --anatomy $E/shoulder.anatomy.json --report out/shoulder.aiw.report.json
./build/aiw bind $E/shoulder.glb -o out/shoulder.gvb.glb --resolution "$res" --report out/shoulder.gvb.report.json
./build/aiw_shoulder measure out/shoulder.gvb.glb out/shoulder.aiw.glb --labels GVB,AIW --json out/measures.json
P="./build/aiw preview"
$P out/shoulder.aiw.glb -o out/fig2-rest.png --view front --size 240x260 --title "REST POSE"
$P out/shoulder.gvb.glb -o out/fig2-gvb.png --view front --animation raise_arm --time 2 --size 240x260 --title "GVB, ARM RAISED"
$P out/shoulder.aiw.glb -o out/fig2-aiw.png --view front --animation raise_arm --time 2 --size 240x260 --title "AIW, ARM RAISED"
$P out/shoulder.aiw.glb -o out/fig3-aiw-back.png --view back --animation raise_arm --frames 4 --size 200x220 --title "AIW, BACK VIEW"
$P out/shoulder.gvb.glb -o out/scapula-weight-gvb.png --view back --bone scapula --size 240x260 --title "GVB: SCAPULA WEIGHT"
$P out/shoulder.aiw.glb -o out/scapula-weight-aiw.png --view back --bone scapula --size 240x260 --title "AIW: SCAPULA WEIGHT"
echo "example: done; see out/"
