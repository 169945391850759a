#!/bin/bash
# Five more interleaved rounds (after interleaved.sh, rounds 4-8) of the two lavapipe cases that missed 3x there:
# Farmer 384 and Swat 512, the same three binaries. Writes ab-gpu-*-{4..8}.json; prints one line per run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/../../.."
export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_ICD_FILENAMES=$VK_DRIVER_FILES
for c in quaternius-MenFarmer/Farmer:384 quaternius-MenSwat/Swat:512; do
  m=data/rigged/${c%%:*}.glb res=${c##*:}
  for i in 4 5 6 7 8; do
    for v in base:"$BASE":auto new:"$NEW":auto new-all:"$NEW":0; do
      IFS=: read -r name bin k <<<"$v"
      out="$here/ab-gpu-$(basename "$m" .glb)-$res-$name-$i.json"
      "$bin" --runs 1 --device gpu --candidates "$k" --resolutions "$res" --json "$out" "$m" >/dev/null 2>&1
      python3 -c "import json,sys; d=json.load(open(sys.argv[1]))['rows'][0]; print(sys.argv[2], round(d['stages']['anatomic distance']['median_s'], 3))" "$out" "gpu $(basename "$m" .glb) $res $name $i"
    done
  done
done
