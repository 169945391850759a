#!/usr/bin/env python3
"""Tables of interleaved.sh's runs: per model and resolution the distance stage of each binary (3 rounds),
the medians of the per-round ratios, and (gpu) the values the relaxation lowered in round 1 of each binary
(they vary by about 1 % from run to run). Usage: table.py gpu|cpu [DIR] (DIR: where the runs are, by default
this folder; first-f2b450e/ holds the first run)"""
import json, os, statistics, sys

device = sys.argv[1] if len(sys.argv) > 1 else "gpu"
here = sys.argv[2] if len(sys.argv) > 2 else os.path.dirname(os.path.abspath(__file__))
names = ["base", "new", "new-all"]
cases = [("Farmer", 384), ("Farmer", 512), ("Swat", 384), ("Swat", 512), ("Witch", 384), ("Witch", 512),
         ("Medieval", 384), ("Medieval", 512), ("RobotExpressive", 384)]


def row(model, res, name, i):
    path = f"{here}/ab-{device}-{model}-{res}-{name}-{i}.json"
    return json.load(open(path))["rows"][0] if os.path.exists(path) else None


def stage(model, res, name, i):
    r = row(model, res, name, i)
    return None if r is None else r["stages"]["anatomic distance"]["median_s"]


print("| model | res | base, K = 4 (s) | new, K = 4 (s) | new, every bone (s) | every bone ÷ new | base ÷ new |"
      + (" values lowered: base / new / every bone |" if device == "gpu" else ""))
print("|---|---:|---|---|---|---:|---:|" + ("---|" if device == "gpu" else ""))
for model, res in cases:
    t = {n: [stage(model, res, n, i) for i in (1, 2, 3)] for n in names}
    if any(None in v for v in t.values()):
        continue
    ratio = lambda a: statistics.median(x / y for x, y in zip(t[a], t["new"]))
    cells = [" / ".join(f"{x:.3f}" for x in t[n]) for n in names]
    line = f"| {model} | {res} | " + " | ".join(cells) + f" | **{ratio('new-all'):.2f}** | {ratio('base'):.2f} |"
    if device == "gpu":
        ups = [row(model, res, n, 1)["distance"]["voxel_updates"] / 1e6 for n in names]
        line += " " + " / ".join(f"{u:.1f} M" for u in ups) + " |"
    print(line)
