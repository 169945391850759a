#!/bin/bash
# Issue #12 item 2 on lavapipe and the CPU: the distance stage of two aiw_bench binaries run in turn, three
# rounds per model and resolution (the VM's speed drifts by tens of percent over minutes, so only runs made
# side by side are compared). BASE: aiw_bench built from 5a5e8a6 (this session's start); NEW: this tree's
# (c52310c; the first run, in first-f2b450e/, was of f2b450e), with --candidates auto (K = 4) and with --candidates 0 (every bone's field, the same grid).
# DEVICE=gpu (lavapipe here) or cpu. Writes ab-*.json here and prints one line per run; table.py makes the
# tables.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/../../.."
export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_ICD_FILENAMES=$VK_DRIVER_FILES
device=${DEVICE:-gpu}
run() {  # NAME BINARY MODEL RES ROUND K
  local name=$1 bin=$2 m=$3 res=$4 i=$5 k=$6
  local out="$here/ab-$device-$(basename "$m" .glb)-$res-$name-$i.json"
  "$bin" --runs 1 --device "$device" --candidates "$k" --resolutions "$res" --json "$out" "$m" >/dev/null 2>&1
  python3 -c "import json,sys; d=json.load(open(sys.argv[1]))['rows'][0]; print(sys.argv[2], round(d['stages']['anatomic distance']['median_s'], 3))" "$out" "$device $(basename "$m" .glb) $res $name $i"
}
cases="quaternius-MenFarmer/Farmer:384 quaternius-MenFarmer/Farmer:512 quaternius-MenSwat/Swat:384 quaternius-MenSwat/Swat:512
quaternius-WomenWitch/Witch:384 quaternius-WomenWitch/Witch:512 quaternius-WomenMedieval/Medieval:384
quaternius-WomenMedieval/Medieval:512 threejs-RobotExpressive/RobotExpressive:384"
for c in $cases; do
  m=data/rigged/${c%%:*}.glb res=${c##*:}
  for i in 1 2 3; do
    run base "$BASE" "$m" "$res" $i auto
    run new "$NEW" "$m" "$res" $i auto
    run new-all "$NEW" "$m" "$res" $i 0
  done
done
