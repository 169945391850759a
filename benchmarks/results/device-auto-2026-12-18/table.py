#!/usr/bin/env python3
"""The crossover table of benchmarks/RESULTS.md section 19 from aiw_bench --device both runs.

Usage: table.py RUN.json [RUN.json ...]. One row per (model, mode, resolution): the grid's voxels, the whole
bind on the CPU and on lavapipe in each run (seconds, "/" between runs), the median of the per-run ratios
CPU / lavapipe (above 1 lavapipe is faster) and the two voxelizer stages' and the distance stage's ratios.
Rows are sorted by grid voxels.
"""
import json
import statistics
import sys

cases = {}
for path in sys.argv[1:]:
    run = json.load(open(path))
    for row in run["rows"]:
        key = (row["model"], row["mode"], row["resolution"])
        case = cases.setdefault(key, {"voxels": row["voxels"]["total"], "bones": row["bones"], "runs": {}})
        case["runs"].setdefault(path, {})[row["path"]] = row


def stage(row, name):
    s = row["stages"].get(name)
    return s["median_s"] if s else None


def ratios(case, name=None):
    out = []
    for pair in case["runs"].values():
        if "cpu" not in pair or "gpu" not in pair:
            continue
        if name is None:
            out.append(pair["cpu"]["bind_total"]["median_s"] / pair["gpu"]["bind_total"]["median_s"])
        elif stage(pair["cpu"], name) and stage(pair["gpu"], name):
            out.append(stage(pair["cpu"], name) / stage(pair["gpu"], name))
    return out


def fmt(xs):
    return f"{statistics.median(xs):.2f}" if xs else "—"


print("| model (bones) | mode | res | grid voxels | bind CPU (s) | bind lavapipe (s) | CPU ÷ lavapipe | voxelize skin | "
      "voxelize anatomy | anatomic distance |")
print("|---|---|---:|---:|---|---|---:|---:|---:|---:|")
for key, case in sorted(cases.items(), key=lambda kv: kv[1]["voxels"]):
    model, mode, res = key
    pairs = [p for p in case["runs"].values() if "cpu" in p and "gpu" in p]
    cpu = " / ".join(f"{p['cpu']['bind_total']['median_s']:.2f}" for p in pairs)
    gpu = " / ".join(f"{p['gpu']['bind_total']['median_s']:.2f}" for p in pairs)
    print(f"| {model} ({case['bones']}) | {mode} | {res} | {case['voxels'] / 2**20:.1f} Mi | {cpu} | {gpu} | "
          f"**{fmt(ratios(case))}** | {fmt(ratios(case, 'voxelize skin'))} | {fmt(ratios(case, 'voxelize anatomy'))} | "
          f"{fmt(ratios(case, 'anatomic distance'))} |")
