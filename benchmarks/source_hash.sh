#!/usr/bin/env bash
# One SHA-256 over every file aiw's binaries are built from (CMakeLists.txt, src/, shaders/,
# benchmarks/*.cpp|hpp), by path and content: device_prepare.sh records it next to the binaries it
# builds, device_check.sh uses those binaries only when the checkout it runs in gives the same hash.
set -euo pipefail
cd "$(dirname "$0")/.."
{ ls CMakeLists.txt; find src shaders -type f; find benchmarks -maxdepth 1 -name '*.cpp' -o -maxdepth 1 -name '*.hpp'; } \
  | LC_ALL=C sort | xargs sha256sum | sha256sum | cut -d' ' -f1
