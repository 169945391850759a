// Memory bandwidth measured in the benchmark's own run, the yardstick for the distance stage's
// modelled traffic: a device-local buffer-to-buffer copy timed by GPU timestamps, and a host memcpy.
// Bandwidth counts the bytes read plus the bytes written (a copy of B bytes moves 2B), in GB/s (1e9).
#pragma once
#include <cstdint>

namespace aiw {
class VulkanContext;
}

namespace aiw::bench {

struct Bandwidth {
  double gbps = 0;     // median over the repetitions
  uint64_t bytes = 0;  // size of one copy
  int repetitions = 0;
};

// vkCmdCopyBuffer of `bytes` (clamped to the device's allocation limit) between two device-local
// buffers, repeated; timed by timestamps (wall time of the submission where the queue has none).
Bandwidth device_copy_bandwidth(VulkanContext& ctx, uint64_t bytes = uint64_t(256) << 20, int repetitions = 5);
// memcpy of `bytes` between two host buffers, repeated.
Bandwidth host_copy_bandwidth(uint64_t bytes = uint64_t(256) << 20, int repetitions = 5);

}  // namespace aiw::bench
