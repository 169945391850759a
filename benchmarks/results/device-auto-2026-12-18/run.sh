#!/usr/bin/env bash
# The runs of benchmarks/RESULTS.md section 19 (2026-12-18 11:37-12:40 UTC, main 32e22e6 / c414c5f, the
# standard 2-core machine, lavapipe): whole binds on both paths, one case after the other, nothing else running.
# FIT_DIR: fits written by `aiw anatomy fit` at 256 (scripts/anatomy_eval.sh writes them as out/anatomy/fit-*).
set -euo pipefail
here="$(cd "$(dirname "$0")/../../.." && pwd)"
bench="${AIW_BENCH:-$here/build/aiw_bench}"
D="$here/data/rigged"
E="$here/examples/shoulder"
FIT_DIR="${FIT_DIR:-$here/out/anatomy}"
export VK_DRIVER_FILES="${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}" VK_ICD_FILENAMES="${VK_DRIVER_FILES}"
for r in 1 2; do  # the K nearest bones (the defaults: heat weights, --candidates auto)
  "$bench" --runs 1 --device both --resolutions 512,768,1024 --candidates auto --json round$r.json \
    --markdown round$r.md -q "$D/khronos-CesiumMan/CesiumMan.glb" "$D/khronos-Fox/Fox.glb" \
    "$D/quaternius-MenFarmer/Farmer.glb" "$D/quaternius-Wolf/Wolf.glb"
done
for r in 1 2; do  # every bone's field, and the shoulder with its hand-made anatomy
  "$bench" --runs 1 --device both --resolutions 384,512,768 --candidates 0 --json all$r.json --markdown all$r.md -q \
    "$D/khronos-CesiumMan/CesiumMan.glb" "$D/khronos-Fox/Fox.glb" "$D/quaternius-Leela/Leela.glb" \
    "$D/khronos-RiggedFigure/RiggedFigure.glb" --anatomy "$E/shoulder.anatomy.json" "$E/shoulder.glb"
done
for res in 384,512 768; do  # the fitted full-body anatomy
  "$bench" --runs 1 --device both --resolutions $res --json "fitted${res/384,512/}.json" \
    --markdown "fitted${res/384,512/}.md" -q --anatomy "$FIT_DIR/fit-Farmer/anatomy.json" \
    "$D/quaternius-MenFarmer/Farmer.glb" --anatomy "$FIT_DIR/fit-CesiumMan/anatomy.json" "$D/khronos-CesiumMan/CesiumMan.glb"
done
python3 "$(dirname "$0")/table.py" round1.json round2.json > tables.md
python3 "$(dirname "$0")/table.py" all1.json all2.json >> tables.md
python3 "$(dirname "$0")/table.py" fitted.json fitted768.json >> tables.md
