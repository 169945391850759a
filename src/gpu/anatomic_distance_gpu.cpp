// GPU anatomic distance (Eq. 1) by brick relaxation: host side of shaders/distance_*.comp.
#include "gpu/anatomic_distance_gpu.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <sstream>

#include "core/error.hpp"
#include "core/units.hpp"
#include "gpu/brick_layout.hpp"
#include "gpu/distance_solver.hpp"
#include "shaders/registry.hpp"
#include "vk/vk_buffer.hpp"
#include "vk/vk_pipeline.hpp"

namespace aiw {
using detail::nothing_to_solve;
using detail::SamplePush;
using detail::Solver;

std::string GpuDistanceStats::summary() const {
  std::ostringstream s;
  s << bones << " bones in " << bone_groups << " groups, " << bricks << " bricks: " << passes << " passes, "
    << brick_visits << " brick visits (max " << max_active << " per pass), " << voxel_updates << " voxel updates, "
    << device_ms << " ms on the device, " << wall_ms << " ms in all";
  return s.str();
}

std::vector<std::vector<uint32_t>> anatomic_distance_gpu(VulkanContext& ctx, const DistanceProblem& problem,
                                                         GpuDistanceStats* stats, const GpuDistanceOptions& options) {
  const TraversalGraph& graph = *problem.graph;
  const auto t0 = std::chrono::steady_clock::now();
  GpuDistanceStats local;
  GpuDistanceStats& st = stats ? *stats : local;
  st = {};
  std::vector<std::vector<uint32_t>> out(problem.class_costs.size());
  if (nothing_to_solve(problem, st)) {
    for (auto& d : out) d.assign(graph.size(), kUnreached);
    return out;
  }
  Solver solver(ctx, problem, st, options);
  // Each group's fields gathered on the device into compact voxel order, a bone per dispatch (its
  // rows padded to 64 voxels, so every binding offset stays aligned).
  const ComputePipeline& gather = ctx.pipeline(shaders::anatomic_distance_sample(), 3, sizeof(SamplePush));
  const uint64_t n = graph.size(), row = (n + 63) / 64 * 64;
  Buffer slots(ctx, n * 4, MemoryUse::DeviceLocal, "slots of the compact voxels");
  slots.upload(solver.layout.slot_of_compact);
  Buffer compact(ctx, uint64_t(solver.group_size) * row * 4, MemoryUse::DeviceLocal, "distance fields, compact");
  solver.run([&](size_t first, uint32_t count) {
    CommandRecorder rec(ctx);
    for (uint32_t b = 0; b < count; ++b)
      rec.dispatch(gather,
                   {BufferRange(solver.dist, b * solver.stride * 4, solver.stride * 4), slots,
                    BufferRange(compact, b * row * 4, n * 4)},
                   SamplePush{uint32_t(n), 1, uint32_t(solver.stride)}, n);
    rec.submit_and_wait();
    // One read-back for the group (each download is a staging copy and a wait on a discrete GPU).
    const std::vector<uint32_t> rows = compact.download_vector<uint32_t>(size_t(count) * row);
    for (uint32_t b = 0; b < count; ++b)
      out[first + b].assign(rows.begin() + long(b * row), rows.begin() + long(b * row + n));
  });
  st.wall_ms = ms_since(t0);
  return out;
}

std::vector<uint32_t> anatomic_distance_gpu_sampled(VulkanContext& ctx, const DistanceProblem& problem,
                                                    const std::vector<int32_t>& sample_voxels, GpuDistanceStats* stats,
                                                    const GpuDistanceOptions& options) {
  const TraversalGraph& graph = *problem.graph;
  const auto t0 = std::chrono::steady_clock::now();
  GpuDistanceStats local;
  GpuDistanceStats& st = stats ? *stats : local;
  st = {};
  const size_t nb = problem.class_costs.size(), nv = sample_voxels.size();
  std::vector<uint32_t> out(nv * nb, kUnreached);
  for (int32_t s : sample_voxels)
    if (s >= 0 && size_t(s) >= graph.size()) fail(ErrorKind::Internal, "sample voxel index out of range");
  if (nothing_to_solve(problem, st) || nv == 0) return out;
  Solver solver(ctx, problem, st, options);
  const ComputePipeline& sample = ctx.pipeline(shaders::anatomic_distance_sample(), 3, sizeof(SamplePush));
  std::vector<uint32_t> slots(nv);
  for (size_t v = 0; v < nv; ++v)
    slots[v] = sample_voxels[v] < 0 ? kNotTraversable : solver.layout.slot_of_compact[size_t(sample_voxels[v])];
  // Vertices per read-back chunk: the result chunk and the slot range must each fit one binding.
  const uint64_t range = ctx.info().max_storage_buffer_range;
  const uint64_t chunk = std::max<uint64_t>(64, std::min<uint64_t>(nv, range / (4 * solver.group_size)) / 64 * 64);
  Buffer slot_buf(ctx, nv * 4, MemoryUse::DeviceLocal, "sample voxels of the vertices");
  slot_buf.upload(slots);
  Buffer result(ctx, std::min<uint64_t>(chunk, nv) * solver.group_size * 4, MemoryUse::DeviceLocal,
                "sampled distances");
  std::vector<uint32_t> host;
  solver.run([&](size_t first, uint32_t count) {
    for (uint64_t v0 = 0; v0 < nv; v0 += chunk) {
      const uint64_t n = std::min<uint64_t>(chunk, nv - v0);
      CommandRecorder rec(ctx);
      rec.dispatch(sample,
                   {BufferRange(solver.dist, 0, uint64_t(count) * solver.stride * 4),
                    BufferRange(slot_buf, v0 * 4, n * 4), BufferRange(result, 0, n * count * 4)},
                   SamplePush{uint32_t(n * count), count, uint32_t(solver.stride)}, n * count);
      rec.submit_and_wait();
      host.resize(n * count);
      result.download(host.data(), host.size() * 4);
      for (uint64_t v = 0; v < n; ++v)
        for (uint32_t b = 0; b < count; ++b) out[(v0 + v) * nb + first + b] = host[v * count + b];
    }
  });
  st.wall_ms = ms_since(t0);
  return out;
}

}  // namespace aiw
