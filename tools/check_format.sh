#!/usr/bin/env bash
# Checks that every C++ file of the repository is formatted as .clang-format says (clang-format-14,
# the version Debian 12 ships; other versions format a few constructs differently). Prints each file
# that differs and exits 1; fix with: clang-format-14 -i FILE.
# Usage: tools/check_format.sh [REPO]     (ctest runs it as the test clang_format)
set -euo pipefail
repo="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
cd "$repo"
formatter="${CLANG_FORMAT:-clang-format-14}"
bad=0
while IFS= read -r -d '' f; do
  if ! "$formatter" --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f (run: $formatter -i $f)"
    bad=1
  fi
done < <(find src tests benchmarks examples fuzz tools -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) \
           -not -path '*/node_modules/*' -print0 | sort -z)
if [ "$bad" -eq 0 ]; then echo "every C++ file is formatted ($formatter)"; fi
exit "$bad"
