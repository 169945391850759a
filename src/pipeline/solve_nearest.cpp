// The K-nearest distance stage on both paths, and --verify for it (pipeline/solve_nearest.hpp).
#include "pipeline/solve_nearest.hpp"

#include "core/error.hpp"
#include "cpu/nearest_bones_pruned.hpp"
#include "gpu/nearest_bones_gpu.hpp"

namespace aiw {
namespace {

// out.sampled[v * bones + b] from the labels: row row_of(v) of `near` for vertex v (skipped where < 0).
template <class RowOf>
void scatter_labels(const NearestBones& near, size_t nv, size_t nb, RowOf row_of, SolveOutput& out) {
  const size_t k = size_t(near.k);
  out.sampled.assign(nv * nb, kUnreached);
  out.kth.assign(nv, kUnreached);
  for (size_t v = 0; v < nv; ++v) {
    const int64_t r = row_of(v);
    if (r < 0) continue;
    out.kth[v] = near.distance[size_t(r) * k + k - 1];
    for (size_t s = 0; s < k; ++s) {
      const size_t i = size_t(r) * k + s;
      if (near.bone[i] != kNoBone) out.sampled[v * nb + near.bone[i]] = near.distance[i];
    }
  }
}

std::string show_label(const NearestBones& n, size_t i, const std::vector<std::string>& names) {
  if (n.bone[i] == kNoBone) return "no bone";
  const std::string name = n.bone[i] < names.size() ? "'" + names[n.bone[i]] + "'" : std::to_string(n.bone[i]);
  return name + " at " + std::to_string(n.distance[i]);
}

}  // namespace

static nlohmann::json cpu_stats(int k, const DistanceProblem& problem, int threads) {
  return {{"path", "cpu"},
          {"algorithm", "per-bone Dijkstra pruned to the K nearest bones per voxel (bucket queue)"},
          {"candidates", k},
          {"metric_groups", bones_by_metric(problem).size()},
          {"threads", threads}};
}

// The CPU path's output from the labels of every voxel.
static SolveOutput cpu_output(const NearestBones& near, const DistanceProblem& problem,
                              const std::vector<int32_t>& sample, int threads) {
  SolveOutput out;
  out.reached.assign(problem.bones(), 0);
  for (uint16_t b : near.bone)
    if (b != kNoBone) ++out.reached[b];
  scatter_labels(
      near, sample.size(), problem.bones(), [&](size_t v) { return int64_t(sample[v]); }, out);
  out.stats = cpu_stats(near.k, problem, threads);
  return out;
}

SolveOutput solve_nearest_cpu(const DistanceProblem& problem, const std::vector<int32_t>& sample, int threads,
                              Progress& progress) {
  progress.check_cancelled();
  if (bones_by_metric(problem).size() > 1) {  // reached_voxels counts the merged rows of every voxel
    const NearestBones near =
        nearest_bones_pruned(problem, problem.candidates, threads, [&](double f) { progress.update(f); });
    return cpu_output(near, problem, sample, threads);
  }
  SolveOutput out;  // one metric group: only the sampled rows outlive the solve
  const NearestBones near = nearest_bones_pruned_at(problem, problem.candidates, threads, sample, out.reached,
                                                    [&](double f) { progress.update(f); });
  scatter_labels(
      near, sample.size(), problem.bones(), [](size_t v) { return int64_t(v); }, out);
  out.stats = cpu_stats(near.k, problem, threads);
  return out;
}

static nlohmann::json gpu_stats(const GpuDistanceStats& stats, const DistanceProblem& problem) {
  nlohmann::json out = gpu_solve_stats(stats, "brick relaxation pruned to the K nearest bones per voxel");
  out["candidates"] = problem.candidates;
  out["metric_groups"] = bones_by_metric(problem).size();
  return out;
}

SolveOutput solve_nearest_gpu(VulkanContext& ctx, const DistanceProblem& problem, const std::vector<int32_t>& sample,
                              Progress& progress) {
  GpuDistanceStats stats;
  GpuDistanceOptions options;
  options.after_batch = [&progress] { progress.check_cancelled(); };
  const NearestBones near = nearest_bones_gpu_sampled(ctx, problem, sample, &stats, options);
  SolveOutput out;
  scatter_labels(
      near, sample.size(), problem.bones(), [](size_t v) { return int64_t(v); }, out);
  out.reached.assign(problem.bones(), -1);
  out.stats = gpu_stats(stats, problem);
  out.device_ms = stats.device_ms;
  return out;
}

SolveOutput verify_nearest(VulkanContext& ctx, const DistanceProblem& problem, const std::vector<int32_t>& sample,
                           int threads, const std::vector<std::string>& names, Progress& progress) {
  GpuDistanceStats stats;
  GpuDistanceOptions options;
  options.after_batch = [&progress] { progress.check_cancelled(); };
  const NearestBones gpu = nearest_bones_gpu(ctx, problem, &stats, options);
  const NearestBones ref =
      nearest_bones_pruned(problem, problem.candidates, threads, [&](double f) { progress.update(f); });
  for (size_t i = 0; i < ref.bone.size(); ++i) {
    if (ref.bone[i] == gpu.bone[i] && ref.distance[i] == gpu.distance[i]) continue;
    const size_t v = i / size_t(ref.k);
    const glm::ivec3 c = problem.graph->coord_of(uint32_t(v));
    fail(ErrorKind::Internal, "--verify: the GPU and CPU K nearest bones differ at voxel (" + std::to_string(c.x) +
                                  ", " + std::to_string(c.y) + ", " + std::to_string(c.z) + "), label " +
                                  std::to_string(i % size_t(ref.k) + 1) + " of " + std::to_string(ref.k) + ": GPU " +
                                  show_label(gpu, i, names) + ", CPU " + show_label(ref, i, names) +
                                  " (fixed-point units, " + std::to_string(kDistanceUnits) + " per voxel)");
  }
  SolveOutput cpu = cpu_output(ref, problem, sample, threads);
  mark_verified(cpu, stats, "the GPU K nearest bones equal the CPU's at every voxel");
  return cpu;
}

}  // namespace aiw
