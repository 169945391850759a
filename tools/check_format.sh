#!/usr/bin/env bash
# Checks that every C++ file of the repository is formatted as .clang-format says (clang-format-14,
# the version Debian 12 ships; other versions format a few constructs differently). Prints each file
# that differs and exits 1; fix with: clang-format-14 -i FILE.
# Usage: tools/check_format.sh [REPO]     (ctest runs it as the test clang_format)
set -euo pipefail
repo="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
cd "$repo"
formatter="${CLANG_FORMAT:-clang-format-14}"
command -v "$formatter" >/dev/null || { echo "$formatter not found: install it (scripts/setup.sh) or set CLANG_FORMAT" >&2; exit 1; }
mapfile -d '' files < <(find src tests benchmarks examples fuzz tools -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) \
                          -not -path '*/node_modules/*' -print0 | sort -z)
# One run over every file; --Werror makes each difference a diagnostic "FILE:LINE:COL: error: ...".
unformatted="$( ("$formatter" --dry-run --Werror "${files[@]}" 2>&1 || true) | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: .*/\1/p' | sort -u)"
if [ -n "$unformatted" ]; then
  while IFS= read -r f; do echo "not formatted: $f (run: $formatter -i $f)"; done <<<"$unformatted"
  exit 1
fi
echo "all ${#files[@]} C++ files are formatted ($formatter)"
