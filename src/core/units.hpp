// Small shared formatting and timing helpers for messages and stats.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace aiw {

// "12 MiB": bytes rounded up to whole mebibytes (for error messages about memory).
inline std::string mib(uint64_t bytes) { return std::to_string((bytes + (uint64_t(1) << 20) - 1) >> 20) + " MiB"; }

// Milliseconds of wall time since t0.
inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace aiw
