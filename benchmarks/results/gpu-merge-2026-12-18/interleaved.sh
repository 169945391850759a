#!/bin/bash
# Every bone's field (--candidates 0) and the default K nearest (auto) one after the other, three times per
# model and resolution, on lavapipe: the VM's speed drifts by tens of percent over minutes, so the two are
# compared run by run. Writes interleaved-MODEL-RES-{k0,kauto}-N.json here (with DEVICE=cpu:
# interleaved-cpu-...); interleaved.py [cpu] makes the table.
set -euo pipefail
device=${DEVICE:-gpu}
tag=$([ "$device" = gpu ] && echo "" || echo "$device-")
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/../../.."
export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_ICD_FILENAMES=$VK_DRIVER_FILES
for m in quaternius-MenFarmer/Farmer quaternius-MenSwat/Swat quaternius-WomenWitch/Witch quaternius-WomenMedieval/Medieval; do
  for res in 384 512; do
    for n in 1 2 3; do
      for k in 0 auto; do
        build/aiw_bench --runs 1 --device "$device" --candidates $k --resolutions $res \
          --json "$here/interleaved-$tag$(basename $m)-$res-k$k-$n.json" data/rigged/$m.glb >/dev/null 2>&1
      done
    done
  done
done
