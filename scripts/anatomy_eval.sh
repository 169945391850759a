#!/usr/bin/env bash
# The figures of docs/anatomy-fit.md and the README's anatomy tables: every humanoid of data/rigged bound
# with GVB and with --anatomy auto at the default resolution, scored against the artists' weights
# (aiw compare), measured with the arm raised 150 degrees (aiw anatomy measure), and the fit sheets;
# then the shoulder example with its hand-made anatomy against the fitted template.
# Usage: scripts/anatomy_eval.sh [OUT_DIR] (default out/anatomy); needs a build in build/ (and Vulkan,
# lavapipe is enough, for the pictures). About 2-3 minutes on 2 cores. AIW=path/to/aiw (and AIW_SHOULDER=
# path/to/aiw_shoulder) measure another build, e.g. a copy of main's for the figures before a change.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$here/out/anatomy}"
aiw="${AIW:-$here/build/aiw}"
aiw_shoulder="${AIW_SHOULDER:-$here/build/aiw_shoulder}"
mkdir -p "$out"
models="khronos-CesiumMan/CesiumMan khronos-RiggedFigure/RiggedFigure quaternius-MenFarmer/Farmer quaternius-MenSwat/Swat
        quaternius-WomenWitch/Witch quaternius-WomenMedieval/Medieval"
rms() { "$aiw" compare "$1" "$2" | awk '/deformation RMS/ {print $3}'; }
echo "| model | GVB | AIW (--anatomy auto) | AIW / GVB |" > "$out/compare.md"
echo "|---|---:|---:|---:|" >> "$out/compare.md"
echo "| model | chest drag GVB | AIW | volume raised/rest GVB | AIW | shoulder top GVB | AIW |" > "$out/raise.md"
echo "|---|---:|---:|---:|---:|---:|---:|" >> "$out/raise.md"
for m in $models; do
  n=$(basename "$m")
  in="$here/data/rigged/$m.glb"
  "$aiw" bind "$in" -o "$out/$n.gvb.glb" -q --device cpu
  "$aiw" bind "$in" -o "$out/$n.aiw.glb" -q --device cpu --anatomy auto --fit-dir "$out/fit-$n" --report "$out/$n.aiw.json"
  g=$(rms "$in" "$out/$n.gvb.glb"); a=$(rms "$in" "$out/$n.aiw.glb")
  echo "| $n | $g | $a | $(python3 -c "print(f'{$a/$g:.2f}')") |" >> "$out/compare.md"
  "$aiw" anatomy measure "$out/$n.gvb.glb" "$out/$n.aiw.glb" --labels GVB,AIW --anatomy "$out/fit-$n/anatomy.json" \
    --json "$out/$n.raise.json" > /dev/null
  python3 - "$out/$n.raise.json" "$n" >> "$out/raise.md" <<'EOF'
import json, sys
g, a = json.load(open(sys.argv[1]))
pct = lambda x: f"{100 * x:.2f}%"
print(f"| {sys.argv[2]} | {pct(g['thorax_drag_rms_per_height'])} | {pct(a['thorax_drag_rms_per_height'])} | "
      f"{g['volume_ratio']:.3f} | {a['volume_ratio']:.3f} | {pct(g['shoulder_top_distance_change_per_height'])} | "
      f"{pct(a['shoulder_top_distance_change_per_height'])} |")
EOF
  "$aiw" anatomy fit "$in" -o "$out/fit-$n" -q --sheet || true
done
# The shoulder: its hand-made anatomy against the template fitted into its skin.
e="$here/examples/shoulder"
"$aiw" bind "$e/shoulder.glb" -o "$out/shoulder.gvb.glb" -q --device cpu
"$aiw" bind "$e/shoulder.glb" -o "$out/shoulder.hand.glb" -q --device cpu --anatomy "$e/shoulder.anatomy.json" 2> /dev/null
"$aiw" bind "$e/shoulder.glb" -o "$out/shoulder.fit.glb" -q --device cpu --anatomy auto --fit-dir "$out/fit-shoulder"
"$aiw_shoulder" measure "$out/shoulder.gvb.glb" "$out/shoulder.hand.glb" "$out/shoulder.fit.glb" \
  --labels GVB,AIW-hand-made,AIW-fitted --json "$out/shoulder.json" > "$out/shoulder.txt"
"$aiw" anatomy fit "$e/shoulder.glb" -o "$out/fit-shoulder" -q --sheet || true
cat "$out/compare.md" "$out/raise.md" "$out/shoulder.txt"
