#include "pipeline/solve.hpp"

#include <algorithm>
#include <atomic>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "gpu/anatomic_distance_gpu.hpp"
#include "pipeline/solve_nearest.hpp"

namespace aiw {
namespace {

size_t count_reached(const std::vector<uint32_t>& d) {
  return size_t(std::count_if(d.begin(), d.end(), [](uint32_t x) { return x != kUnreached; }));
}

}  // namespace

// Dijkstra for every bone (bones in parallel); `visit(b, field)` sees each bone's whole field. Fills the
// sampled distances and reached counts of `out`.
template <class Visit>
void solve_each_bone_cpu(const DistanceProblem& problem, const std::vector<int32_t>& sample, int threads,
                         Progress& progress, SolveOutput& out, Visit visit) {
  const size_t nb = problem.bones(), nv = sample.size();
  out.sampled.assign(nv * nb, kUnreached);
  out.reached.assign(nb, 0);
  std::atomic<size_t> finished{0};
  parallel_for(nb, std::max(1, threads), [&](size_t b) {
    progress.check_cancelled();  // a cancelled bind starts no further bone (update() checks after each)
    const std::vector<uint32_t> d = anatomic_distance_dijkstra(problem, b);
    out.reached[b] = int64_t(count_reached(d));
    for (size_t v = 0; v < nv; ++v)
      if (sample[v] >= 0) out.sampled[v * nb + b] = d[size_t(sample[v])];
    visit(b, d);
    progress.update(double(++finished) / double(nb));
  });
  out.stats = {{"path", "cpu"}, {"algorithm", "Dijkstra (bucket queue)"}, {"threads", threads}};
}

SolveOutput solve_distances_cpu(const DistanceProblem& problem, const std::vector<int32_t>& sample, int threads,
                                Progress& progress) {
  if (problem.nearest_only()) return solve_nearest_cpu(problem, sample, threads, progress);
  SolveOutput out;
  solve_each_bone_cpu(problem, sample, threads, progress, out, [](size_t, const std::vector<uint32_t>&) {});
  return out;
}

SolveOutput solve_distances_gpu(VulkanContext& ctx, const DistanceProblem& problem, const std::vector<int32_t>& sample,
                                Progress& progress) {
  if (problem.nearest_only()) return solve_nearest_gpu(ctx, problem, sample, progress);
  GpuDistanceStats stats;
  GpuDistanceOptions options;
  options.after_batch = [&progress] { progress.check_cancelled(); };
  SolveOutput out;
  out.sampled = anatomic_distance_gpu_sampled(ctx, problem, sample, &stats, options);
  out.reached.assign(problem.bones(), -1);
  out.stats = gpu_solve_stats(stats, "brick relaxation");
  out.device_ms = stats.device_ms;
  return out;
}

SolveOutput verify_distances(VulkanContext& ctx, const DistanceProblem& problem, const std::vector<int32_t>& sample,
                             int threads, const std::vector<std::string>& names, Progress& progress) {
  if (problem.nearest_only()) return verify_nearest(ctx, problem, sample, threads, names, progress);
  GpuDistanceStats stats;
  GpuDistanceOptions options;
  options.after_batch = [&progress] { progress.check_cancelled(); };
  const auto fields = anatomic_distance_gpu(ctx, problem, &stats, options);
  // per bone, the first voxel where the GPU field differs from Dijkstra's (SIZE_MAX: none)
  std::vector<size_t> first(problem.bones(), SIZE_MAX);
  std::vector<uint32_t> cpu_value(problem.bones(), 0);
  SolveOutput cpu;
  solve_each_bone_cpu(problem, sample, threads, progress, cpu, [&](size_t b, const std::vector<uint32_t>& ref) {
    for (size_t i = 0; i < ref.size(); ++i)
      if (fields[b][i] != ref[i]) {
        first[b] = i;
        cpu_value[b] = ref[i];
        return;
      }
  });
  const TraversalGraph& g = *problem.graph;
  for (size_t b = 0; b < first.size(); ++b) {
    if (first[b] == SIZE_MAX) continue;
    const size_t i = first[b];
    const glm::ivec3 c = g.spec.coord(g.voxel_of_compact[i]);
    auto show = [](uint32_t x) { return x == kUnreached ? std::string("unreached") : std::to_string(x); };
    fail(ErrorKind::Internal, "--verify: the GPU and CPU anatomic distances differ for bone '" + names[b] +
                                  "' at voxel (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ", " +
                                  std::to_string(c.z) + "): GPU " + show(fields[b][i]) + ", CPU " + show(cpu_value[b]) +
                                  " (fixed-point units, " + std::to_string(kDistanceUnits) + " per voxel)");
  }
  mark_verified(cpu, stats, "the GPU distance fields equal the CPU Dijkstra at every voxel of every bone");
  return cpu;
}

nlohmann::json gpu_solve_stats(const GpuDistanceStats& stats, const std::string& algorithm) {
  return {{"path", "gpu"},
          {"algorithm", algorithm},
          {"bone_groups", stats.bone_groups},
          {"bricks", stats.bricks},
          {"passes", stats.passes},
          {"brick_visits", stats.brick_visits},
          {"voxel_updates", stats.voxel_updates},
          {"max_active", stats.max_active},
          {"device_ms", stats.device_ms},
          {"wall_ms", stats.wall_ms}};
}

void mark_verified(SolveOutput& cpu, const GpuDistanceStats& gpu, const std::string& what) {
  cpu.stats["verified"] = what;
  cpu.stats["gpu_passes"] = gpu.passes;
  cpu.stats["gpu_device_ms"] = gpu.device_ms;
  cpu.device_ms = gpu.device_ms;
}

}  // namespace aiw
