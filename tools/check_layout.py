#!/usr/bin/env python3
"""Checks that the README's "## Layout" section names every folder of the tree it should describe.

Every top-level folder tracked by git, every folder directly under src/ and under data/ must appear in
that section in backticks, as itself or a path inside it (`src/cpu/`, `.ci/run`), and every folder the section names must exist, so the
map and the tree cannot drift apart. Exits 1 naming what is missing. Usage: check_layout.py [REPO]
"""
import os
import re
import subprocess
import sys


def layout_section(readme):
    text = open(readme, encoding="utf-8").read()
    m = re.search(r"^## Layout\n(.*?)(?=^## )", text, re.S | re.M)
    if not m:
        sys.exit(f"{readme}: no '## Layout' section")
    return m.group(1)


def tracked_folders(repo):
    files = subprocess.run(["git", "-C", repo, "ls-files"], capture_output=True, text=True, check=True).stdout.split()
    folders = set()
    for f in files:
        parts = f.split("/")
        if len(parts) > 1:
            folders.add(parts[0] + "/")
        if len(parts) > 2 and parts[0] in ("src", "data"):
            folders.add(parts[0] + "/" + parts[1] + "/")
    return folders


def main():
    repo = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    section = layout_section(os.path.join(repo, "README.md"))
    tokens = set(re.findall(r"`([A-Za-z0-9_.\-/]+)`", section))
    named = {t for t in tokens if t.endswith("/")}
    bad = []
    for folder in sorted(tracked_folders(repo)):
        if not any(t.startswith(folder) for t in tokens):
            bad.append(f"README.md, section Layout: folder {folder} is not described (add a line for `{folder}`)")
    for folder in sorted(named):
        if not os.path.isdir(os.path.join(repo, folder)):
            bad.append(f"README.md, section Layout: names `{folder}`, which is not a folder of the tree")
    for line in bad:
        print(line)
    if not bad:
        print(f"README layout names all {len(tracked_folders(repo))} folders")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
