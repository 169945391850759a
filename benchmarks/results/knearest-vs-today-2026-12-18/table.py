#!/usr/bin/env python3
"""Tables of interleaved.sh's runs: per model and resolution the distance stage of each binary (3 rounds),
and the medians of the per-round ratios. Usage: table.py [cpu]"""
import glob, json, os, statistics, sys

here = os.path.dirname(os.path.abspath(__file__))
tag = "cpu-" if len(sys.argv) > 1 and sys.argv[1] == "cpu" else ""
names = ["today", "base", "new", "new-all"] if not tag else ["today", "new", "new-all"]
cases = [("Farmer", 384), ("Farmer", 512), ("Swat", 384), ("Swat", 512), ("Witch", 384), ("Witch", 512),
         ("Medieval", 384), ("Medieval", 512), ("RobotExpressive", 384)]


def stage(model, res, name, i):
    path = f"{here}/ab-{tag}{model}-{res}-{name}-{i}.json"
    if not os.path.exists(path):
        return None
    row = json.load(open(path))["rows"][0]
    return row["stages"]["anatomic distance"]["median_s"]


head = "| model | res | " + " | ".join(f"{n} (3 runs, s)" for n in names)
head += " | today ÷ new | every bone ÷ new |" + (" base ÷ new |" if not tag else "")
print(head)
print("|---|---:|" + "---|" * len(names) + "---:|---:|" + ("---:|" if not tag else ""))
for model, res in cases:
    t = {n: [stage(model, res, n, i) for i in (1, 2, 3)] for n in names}
    if any(None in v for v in t.values()):
        continue
    ratio = lambda a: statistics.median(x / y for x, y in zip(t[a], t["new"]))
    cells = [" / ".join(f"{x:.3f}" for x in t[n]) for n in names]
    line = f"| {model} | {res} | " + " | ".join(cells) + f" | **{ratio('today'):.2f}** | {ratio('new-all'):.2f} |"
    if not tag:
        line += f" {ratio('base'):.2f} |"
    print(line)
