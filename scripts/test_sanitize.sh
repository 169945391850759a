#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer (-DAIW_SANITIZE=ON) in
# build-asan/ and runs it with ctest: any memory error or undefined behaviour in aiw's code (the library,
# the `aiw` command the CLI tests start, the tests) fails the test that hit it.
# Usage: scripts/test_sanitize.sh      (after scripts/setup.sh; .ci/run calls it after scripts/test.sh)
#
# [gpu] tests run too, on lavapipe: Mesa's driver and the Vulkan loader are not instrumented, so ASan
# checks aiw's side of every call. LeakSanitizer stays on, with suppressions (scripts/lsan.supp) for what
# Mesa, LLVM and the loader keep allocated until exit (leak reports there are theirs, not aiw's); the
# programs of this build keep those libraries loaded so the reports can name them (cmake/sanitize_keep_libraries.cpp).
# Benchmarks are left out (their tests need aiw_bench, a timing tool); the build ~15-20 minutes and the run ~6 minutes on 2 cores.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DAIW_SANITIZE=ON -DAIW_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j "$(nproc)" --target aiw aiw_tests
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] && ! ls /usr/share/vulkan/icd.d/ | grep -qv lvp; then
  export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
fi
export ASAN_OPTIONS="abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$here/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cd build-asan
ctest --output-on-failure -j 2 --timeout 1800
