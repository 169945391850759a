#!/bin/bash
# Issue #12 item 2's "3x faster than today": the distance stage of aiw_bench binaries run in turn, three rounds
# per model and resolution (the VM's speed drifts by tens of percent over minutes, so only runs made side by
# side are compared). TODAY: aiw_bench built from b739316 (main when issue #12 was filed: every bone's field,
# no --candidates); BASE: from 7d623bc (this session's start, K nearest); NEW: this tree's (K nearest, and
# --candidates 0: every bone's field). DEVICE=gpu (lavapipe here) or cpu. Writes ab-*.json here (cpu- prefix
# with DEVICE=cpu) and prints one line per run; table.py makes the tables.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/../../.."
export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_ICD_FILENAMES=$VK_DRIVER_FILES
device=${DEVICE:-gpu}
tag=$([ "$device" = gpu ] && echo "" || echo "cpu-")
run() {  # NAME BINARY MODEL RES ROUND [--candidates K]
  local name=$1 bin=$2 m=$3 res=$4 i=$5
  shift 5
  local out="$here/ab-$tag$(basename "$m" .glb)-$res-$name-$i.json"
  "$bin" --runs 1 --device "$device" "$@" --resolutions "$res" --json "$out" "$m" >/dev/null 2>&1
  python3 -c "import json,sys; d=json.load(open(sys.argv[1]))['rows'][0]; print(sys.argv[2], round(d['stages']['anatomic distance']['median_s'], 3))" "$out" "$(basename "$m" .glb) $res $name $i"
}
cases="quaternius-MenFarmer/Farmer:384 quaternius-MenFarmer/Farmer:512 quaternius-MenSwat/Swat:384 quaternius-MenSwat/Swat:512
quaternius-WomenWitch/Witch:384 quaternius-WomenWitch/Witch:512 quaternius-WomenMedieval/Medieval:384
quaternius-WomenMedieval/Medieval:512 threejs-RobotExpressive/RobotExpressive:384"
for c in $cases; do
  m=data/rigged/${c%%:*}.glb res=${c##*:}
  for i in 1 2 3; do
    run today "$TODAY" "$m" "$res" $i
    [ "$device" = gpu ] && run base "$BASE" "$m" "$res" $i --candidates auto
    run new "$NEW" "$m" "$res" $i --candidates auto
    run new-all "$NEW" "$m" "$res" $i --candidates 0
  done
done
