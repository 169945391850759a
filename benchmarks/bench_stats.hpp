// Small statistics and process facts for aiw_bench: median and spread of repeated timings, the
// least-squares log-log slope of a cost against resolution, and the peak resident memory of this
// process between two points (Linux: /proc/self/clear_refs resets the high-water mark).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace aiw::bench {

struct Spread {
  double median = 0, min = 0, max = 0;
  // (max - min) / median, 0 for a single sample or a zero median.
  double relative() const { return median > 0 ? (max - min) / median : 0.0; }
};
Spread spread_of(std::vector<double> samples);

// Slope b of log(y) = a + b log(x) by least squares; needs >= 2 distinct x, all x, y > 0 (y is
// clamped to 1e-9 so that a zero time does not break the fit). NaN when it cannot be fitted.
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

// Returns freed heap memory to the system and resets the process's peak resident memory to what it
// then holds; false where the kernel does not
// allow it (then peak_resident_now() is the peak since the process started).
bool reset_peak_resident();
// Peak resident memory (VmHWM) in bytes since the process started or the last reset.
size_t peak_resident_now();

// "AMD EPYC (2 cores)": the CPU model and the cores this process may use.
std::string host_cpu_summary();

}  // namespace aiw::bench
