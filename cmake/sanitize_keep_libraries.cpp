// Linked into aiw's programs only in the sanitizer build (-DAIW_SANITIZE=ON, scripts/test_sanitize.sh).
//
// The Vulkan loader unloads the driver and layers it opened (lavapipe, Mesa's device-select layer, the
// validation layer) when the last instance is destroyed. What those libraries keep allocated until
// then is reported by LeakSanitizer at exit, but from addresses of a library no longer mapped, so the
// report names "<unknown module>" and no suppression (scripts/lsan.supp names the libraries) can match
// it. Making dlclose keep every library loaded, as a process that exits anyway loses nothing by, lets
// each report name its library: leaks of Mesa, LLVM and the loader are suppressed by name, and a leak
// whose stack reaches aiw's code still fails the test. The definition interposes libc's for every
// library of the process (the executable exports it: -Wl,--export-dynamic-symbol=dlclose in CMake).
extern "C" int dlclose(void*) { return 0; }
