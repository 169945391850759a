// K nearest bones per voxel on the GPU: host side of shaders/nearest_bones_*.comp and the pruned relaxation
// (nearest_bones_gpu.hpp).
#include "gpu/nearest_bones_gpu.hpp"

#include <algorithm>
#include <chrono>

#include "cpu/nearest_bones_pruned.hpp"
#include "cpu/pruning_order.hpp"
#include "gpu/distance_solver.hpp"

namespace aiw {
namespace {

constexpr uint32_t kMergeRowInRegisters = 8;  // ROW_MAX of nearest_bones_merge.comp

struct MergePush {
  uint32_t count, bones, stride, k, first, offset, len, empty;
};
struct RowSamplePush {
  uint32_t count, k, first, voxels;
};

// Compact voxels per chunk of the label rows: as many as one binding holds, a multiple of 1024 (so every
// chunk's offset is aligned for any storage-buffer offset alignment up to 4 KiB).
uint64_t chunk_voxels(uint64_t range, uint32_t k, uint64_t voxels) {
  const uint64_t fit = range / (uint64_t(k) * 8) / 1024 * 1024;
  return std::max<uint64_t>(1024, std::min(fit, voxels));
}

// The problem with its bones reordered: metric group after metric group, each in pruning order.
struct OrderedBones {
  DistanceProblem problem;
  std::vector<uint32_t> ids;                       // per reordered bone: its index in the caller's problem
  std::vector<std::pair<size_t, size_t>> metrics;  // per metric group: [first, end) of the reordered bones
};

OrderedBones ordered_bones(const DistanceProblem& p) {
  OrderedBones out;
  out.problem.graph = p.graph;
  out.problem.neighbors = p.neighbors;
  for (const auto& group : bones_by_metric(p)) {
    const size_t first = out.ids.size();
    for (uint32_t b : pruning_order(p, group, p.candidates)) {
      out.ids.push_back(b);
      out.problem.class_costs.push_back(p.class_costs[b]);
      out.problem.sources.push_back(p.sources[b]);
    }
    out.metrics.emplace_back(first, out.ids.size());
  }
  return out;
}

void check_k(const DistanceProblem& p, int k) {
  if (k < 1) fail(ErrorKind::Internal, "nearest bones: K must be at least 1");
  if (uint32_t(k) > kMaxCandidatesGpu)
    fail(ErrorKind::Usage, "--candidates " + std::to_string(k) + " is more than the Vulkan path takes (" +
                               std::to_string(kMaxCandidatesGpu) + "); use fewer candidates or --device cpu");
  if (p.bones() >= kNoBone) fail(ErrorKind::Internal, "nearest bones: too many bones");
}

// The rows of K labels on the device and the relaxation that prunes against them.
struct NearestSolver {
  VulkanContext& ctx;
  uint32_t k;
  detail::Solver solver;
  uint64_t voxels;
  const ComputePipeline* merge;
  uint64_t chunk;                            // compact voxels per binding of the rows (chunk_voxels)
  Buffer labels, kth_d, slots, ids, merged;  // labels: [voxel * k + i] = (distance, bone) words
  std::vector<uint32_t> bone_ids;            // per reordered bone: its index in the labels (the caller's)

  NearestSolver(VulkanContext& c, const OrderedBones& ob, int kk, GpuDistanceStats& stats,
                const GpuDistanceOptions& options)
      : ctx(c), k(uint32_t(kk)), solver(c, ob.problem, stats, with_group(options, kk)),
        voxels(ob.problem.graph->size()), bone_ids(ob.ids) {
    const uint64_t row_bytes = voxels * k * 8;
    chunk = chunk_voxels(ctx.info().max_storage_buffer_range, k, voxels);
    if (options.label_chunk_voxels) chunk = std::min(chunk, std::max<uint64_t>(1024, options.label_chunk_voxels));
    merge = &ctx.pipeline(shaders::nearest_bones_merge(), 6, sizeof(MergePush),
                          {k <= kMergeRowInRegisters ? k : 0u});  // ROW
    labels = Buffer(ctx, row_bytes, MemoryUse::DeviceLocal, "K nearest labels");
    // The K-th labels' distances, one word per slot, so that they fit a binding as a bone's field does.
    kth_d = Buffer(ctx, solver.stride * 4, MemoryUse::DeviceLocal, "K-th best label's distance per slot");
    slots = Buffer(ctx, voxels * 4, MemoryUse::DeviceLocal, "slots of the compact voxels");
    slots.upload(solver.layout.slot_of_compact);
    merged = Buffer(ctx, voxels * 4, MemoryUse::DeviceLocal, "voxels a group of bones reached");
    ids = Buffer(ctx, uint64_t(solver.group_size) * 4, MemoryUse::DeviceLocal, "bone ids of a group");
    solver.kth_d = &kth_d;
  }

  // The label rows of compact voxels [first, first + n) as one binding.
  BufferRange rows(uint64_t first, uint64_t n) const { return BufferRange(labels, first * k * 8, n * k * 8); }

  static GpuDistanceOptions with_group(GpuDistanceOptions o, int kk) {
    if (o.bones_per_group == 0) o.bones_per_group = uint32_t(kk);
    return o;
  }

  // The compact voxels of the bricks that the last group's passes wrote (a bone's sources' bricks and
  // their neighbours, and every brick a pass listed: its stamp is set), ascending, and where each chunk's
  // part starts (chunk c: [starts[c], starts[c + 1])). No other voxel was reached by the group: the passes
  // write only the bricks they list, and everything else is still FAR. Compact voxels are numbered brick
  // by brick in slot order (traversal_graph.hpp), so listing the bricks in order lists them ascending.
  std::vector<uint32_t> reached_voxels(uint32_t count, std::vector<uint32_t>& starts) const {
    const uint32_t nbricks = solver.layout.bricks;
    const std::vector<uint32_t> stamp = solver.stamps.download_vector<uint32_t>(uint64_t(count) * nbricks);
    std::vector<uint8_t> brick(nbricks, 0);
    for (uint32_t e = 0; e < stamp.size(); ++e)
      if (stamp[e] != 0) brick[e % nbricks] = 1;
    for (uint32_t e : solver.first_entries) brick[e % nbricks] = 1;
    const std::vector<int32_t>& compact_of_slot = solver.graph.compact_of_slot;
    std::vector<uint32_t> out;
    out.reserve(size_t(std::count(brick.begin(), brick.end(), 1)) * kBrickVoxels);
    for (uint32_t b = 0; b < nbricks; ++b)
      if (brick[b])
        for (uint64_t s = uint64_t(b) * kBrickVoxels; s < uint64_t(b + 1) * kBrickVoxels; ++s)
          if (compact_of_slot[s] >= 0) out.push_back(uint32_t(compact_of_slot[s]));
    const size_t chunks = size_t((voxels + chunk - 1) / chunk);
    starts.assign(chunks + 1, 0);
    for (uint32_t v : out) ++starts[v / chunk + 1];
    for (size_t c = 0; c < chunks; ++c) starts[c + 1] += starts[c];
    return out;
  }

  // Adds the group's fields at the voxels it reached to the rows and puts those voxels of the fields back to
  // FAR, their start for the next group (shaders/nearest_bones_merge.comp).
  void merge_group(size_t f, uint32_t count) {
    std::vector<uint32_t> starts;
    const std::vector<uint32_t> reached = reached_voxels(count, starts);
    if (reached.empty()) return;
    merged.upload(reached);
    ids.upload(std::vector<uint32_t>(bone_ids.begin() + long(f), bone_ids.begin() + long(f + count)));
    CommandRecorder rec(ctx);
    for (size_t c = 0; c + 1 < starts.size(); ++c) {
      const uint32_t n = starts[c + 1] - starts[c];
      if (n == 0) continue;
      const uint64_t first = uint64_t(c) * chunk, len = std::min(chunk, voxels - first);
      rec.dispatch(*merge,
                   {BufferRange(solver.dist, 0, uint64_t(count) * solver.stride * 4), slots, merged, ids,
                    rows(first, len), kth_d},
                   MergePush{n, count, uint32_t(solver.stride), k, uint32_t(first), starts[c], uint32_t(len),
                             solver.continued ? 0u : 1u},
                   n);
    }
    rec.submit_and_wait();
  }

  // Solves reordered bones [first, end) (one metric) into the rows, from empty rows.
  void solve_metric(size_t first, size_t end) {
    {
      CommandRecorder rec(ctx);
      static_assert(kUnreached == kNoLabel);
      rec.fill(labels, kUnreached);  // every label (UNREACHED, NO_LABEL): empty rows
      rec.fill(kth_d, kUnreached);   // the empty row's last label
      rec.submit_and_wait();
    }
    for (size_t f = first; f < end; f += solver.group_size) {
      const uint32_t count = uint32_t(std::min<size_t>(solver.group_size, end - f));
      solver.continued = f != first;  // the first group makes its fields; its K-th labels are all empty
      solver.solve_group(f, count);
      merge_group(f, count);
    }
  }
};

NearestBones empty_rows(size_t n, int k) {
  NearestBones out;
  out.k = k;
  out.distance.assign(n * size_t(k), kUnreached);
  out.bone.assign(n * size_t(k), kNoBone);
  return out;
}

// Host labels from the device's (distance, bone) word pairs (NO_LABEL -> kNoBone).
NearestBones to_nearest(const std::vector<uint32_t>& labels, int k) {
  NearestBones out;
  out.k = k;
  const size_t n = labels.size() / 2;
  out.distance.resize(n);
  out.bone.resize(n);
  for (size_t i = 0; i < n; ++i) {
    out.distance[i] = labels[2 * i];
    out.bone[i] = labels[2 * i + 1] == kNoLabel ? kNoBone : uint16_t(labels[2 * i + 1]);
  }
  return out;
}

// Solves every metric group and hands each group's rows to `read`, whose results are merged per row.
template <class Read>
NearestBones solve_all(VulkanContext& ctx, const DistanceProblem& problem, size_t rows, GpuDistanceStats* stats,
                       const GpuDistanceOptions& options, Read read) {
  const auto t0 = std::chrono::steady_clock::now();
  GpuDistanceStats local;
  GpuDistanceStats& st = stats ? *stats : local;
  st = {};
  const int k = problem.candidates;
  check_k(problem, k);
  if (detail::nothing_to_solve(problem, st) || rows == 0) return empty_rows(rows, k);
  const OrderedBones ob = ordered_bones(problem);
  NearestSolver ns(ctx, ob, k, st, options);
  std::vector<NearestBones> parts;
  for (const auto& [first, end] : ob.metrics) {
    ns.solve_metric(first, end);
    parts.push_back(read(ns));
  }
  st.wall_ms = ms_since(t0);
  if (parts.size() == 1) return std::move(parts[0]);
  return merge_nearest_groups(parts, rows, k);
}

}  // namespace

NearestBones nearest_bones_gpu(VulkanContext& ctx, const DistanceProblem& problem, GpuDistanceStats* stats,
                               const GpuDistanceOptions& options) {
  const size_t n = problem.graph->size();
  return solve_all(ctx, problem, n, stats, options, [&](NearestSolver& ns) {
    const size_t words = n * size_t(ns.k);
    return to_nearest(ns.labels.download_vector<uint32_t>(2 * words), int(ns.k));
  });
}

NearestBones nearest_bones_gpu_sampled(VulkanContext& ctx, const DistanceProblem& problem,
                                       const std::vector<int32_t>& sample_voxels, GpuDistanceStats* stats,
                                       const GpuDistanceOptions& options) {
  for (int32_t s : sample_voxels)
    if (s >= 0 && size_t(s) >= problem.graph->size()) fail(ErrorKind::Internal, "sample voxel index out of range");
  const size_t nv = sample_voxels.size();
  std::unique_ptr<Buffer> samples, out;
  return solve_all(ctx, problem, nv, stats, options, [&](NearestSolver& ns) {
    const uint64_t words = uint64_t(nv) * ns.k;
    if (!samples) {
      samples = std::make_unique<Buffer>(ctx, nv * 4, MemoryUse::DeviceLocal, "sample voxels of the vertices");
      samples->upload(sample_voxels);
      out = std::make_unique<Buffer>(ctx, words * 8, MemoryUse::DeviceLocal, "K nearest labels of the vertices");
    }
    const ComputePipeline& read = ctx.pipeline(shaders::nearest_bones_sample(), 3, sizeof(RowSamplePush));
    CommandRecorder rec(ctx);
    for (uint64_t first = 0; first < ns.voxels; first += ns.chunk) {
      const uint64_t n = std::min(ns.chunk, ns.voxels - first);
      rec.dispatch(read, {ns.rows(first, n), *samples, *out},
                   RowSamplePush{uint32_t(words), ns.k, uint32_t(first), uint32_t(n)}, words);
      rec.barrier();
    }
    rec.submit_and_wait();
    return to_nearest(out->download_vector<uint32_t>(2 * words), int(ns.k));
  });
}

}  // namespace aiw
