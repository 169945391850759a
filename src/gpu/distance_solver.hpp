// The brick relaxation's host side (internal to src/gpu): the device buffers, pipelines and passes that solve
// a DistanceProblem's bones group by group, shared by anatomic_distance_gpu.cpp (whole fields, every bone)
// and nearest_bones_gpu.cpp (the K nearest bones per voxel, with pruning). Method and contract:
// anatomic_distance_gpu.hpp; the kernels: shaders/anatomic_distance_*.comp.
#pragma once
#include <algorithm>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"
#include "gpu/anatomic_distance_gpu.hpp"
#include "gpu/brick_layout.hpp"
#include "shaders/registry.hpp"
#include "vk/vk_buffer.hpp"
#include "vk/vk_pipeline.hpp"

namespace aiw::detail {

// The control words (kCtrl*) and kEntriesPerGroup are shared with the shaders: core/shared_constants.h.
constexpr uint32_t kHistory = kCtrlHistoryWords;  // most passes per batch (one history word each)
constexpr uint32_t kControlWords = kCtrlHistory + kHistory;
constexpr uint32_t kMaxLocalIterations = 16;  // keeps every loop of the shaders tiny (lavapipe's cut)
constexpr uint32_t kMaxBonesPerGroup = 64;
constexpr uint64_t kMaxPasses = 10'000'000;  // a guard only: the passes stop when nothing changes

struct PassPush {  // shaders/include/anatomic_distance_pass.glsl
  uint32_t parity, stamp, nbricks, nclasses, list_capacity, local_iterations, lower_bounds, prune;
};
struct FinalizePush {
  uint32_t parity, max_groups_x, history_index;
};
struct InitPush {
  uint32_t count;
};
struct SeedPush {
  uint32_t count;
};
struct SamplePush {
  uint32_t count, bones, stride;
};

inline void check_inputs(const DistanceProblem& problem, uint32_t classes) {
  const TraversalGraph& graph = *problem.graph;
  const auto& costs = problem.class_costs;
  const auto& sources = problem.sources;
  neighbor_offsets(problem.neighbors);  // throws Error(Usage) for anything but 6 or 26
  if (costs.size() != sources.size())
    fail(ErrorKind::Internal, "GPU distance: " + std::to_string(costs.size()) + " cost tables for " +
                                  std::to_string(sources.size()) + " source lists");
  for (size_t b = 0; b < costs.size(); ++b) {
    if (costs[b].size() < classes) fail(ErrorKind::Internal, "GPU distance: a cost table misses muscle classes");
    for (const auto& c : costs[b])
      for (uint32_t x : c)
        if (x < kDistanceUnits) fail(ErrorKind::Internal, "a step costs less than one voxel width");
    for (uint32_t s : sources[b])
      if (s >= graph.size()) fail(ErrorKind::Internal, "source voxel index out of range");
  }
}

// True (and the stats filled) when there is no voxel or no bone: then no device work is needed.
inline bool nothing_to_solve(const DistanceProblem& problem, GpuDistanceStats& stats) {
  if (problem.graph->size() != 0 && !problem.class_costs.empty()) return false;
  check_inputs(problem, 0);
  stats.bones = uint32_t(problem.class_costs.size());
  return true;
}

// Everything a solve keeps on the device across bone groups.
struct Solver {
  VulkanContext& ctx;
  const TraversalGraph& graph;
  int neighbors;
  const std::vector<std::vector<std::array<uint32_t, 3>>>& costs;
  const std::vector<std::vector<uint32_t>>& sources;
  GpuDistanceStats& stats;
  uint32_t local_iterations, max_groups_x;
  std::function<void()> after_batch;
  BrickLayout layout;
  uint64_t stride = 0;  // slots per bone
  uint32_t group_size = 0;
  // Pruning (nearest_bones_gpu.cpp): per slot the distance of the K-th best finished label of the bones
  // solved before; the relaxation then does not lower a voxel to a value above it (nearest_bones_pruned.hpp).
  // Null: no pruning.
  const Buffer* kth_d = nullptr;
  // The last group's first active list (bone * bricks + brick): its sources' bricks and their neighbours.
  std::vector<uint32_t> first_entries;
  // Set by the K-nearest solve after a metric's first group: that group's merge filled K-th labels to prune
  // against and put every field value it read back to FAR (nearest_bones_merge.comp), so the next group
  // starts from the fields as they are. Unset: the fields are made anew and no K-th label is read.
  bool continued = false;
  const ComputePipeline *relax_plain = nullptr, *relax_pruned = nullptr;  // made on first use (relax())
  const ComputePipeline *mark = nullptr, *finalize = nullptr, *init = nullptr, *seed = nullptr;
  Buffer slot_class, brick_class, neighbor, control, costs_buf, lists, stamps, visits, dist, seeds;

  Solver(VulkanContext& c, const DistanceProblem& p, GpuDistanceStats& st, const GpuDistanceOptions& opt)
      : ctx(c), graph(*p.graph), neighbors(p.neighbors), costs(p.class_costs), sources(p.sources), stats(st),
        local_iterations(std::clamp<uint32_t>(opt.local_iterations, 1, kMaxLocalIterations)),
        max_groups_x(opt.max_groups_x ? std::min(opt.max_groups_x, c.info().max_workgroup_count[0])
                                      : c.info().max_workgroup_count[0]),
        after_batch(opt.after_batch), layout(make_brick_layout(*p.graph)) {
    check_inputs(p, layout.classes);
    const std::vector<uint32_t> spec = {uint32_t(neighbors)};  // NEIGHBORS
    mark = &ctx.pipeline(shaders::anatomic_distance_mark(), 7, sizeof(PassPush), spec);
    finalize = &ctx.pipeline(shaders::anatomic_distance_finalize(), 1, sizeof(FinalizePush));
    init = &ctx.pipeline(shaders::anatomic_distance_init(), 2, sizeof(InitPush));
    seed = &ctx.pipeline(shaders::anatomic_distance_seed(), 2, sizeof(SeedPush));
    check_group_size(*mark);

    stride = uint64_t(layout.bricks) * kBrickVoxels;
    const uint64_t range = ctx.info().max_storage_buffer_range;
    const uint64_t per_bone = stride * 4;
    if (per_bone > range)
      fail(ErrorKind::Device, "the voxel graph (" + std::to_string(graph.size()) + " traversable voxels in " +
                                  std::to_string(layout.bricks) + " bricks) needs " + mib(per_bone) +
                                  " per bone on the GPU, more than the device binds at once (" + mib(range) +
                                  "); lower the resolution or run the distance on the CPU");
    group_size = uint32_t(std::min<uint64_t>({costs.size(), range / per_bone, kMaxBonesPerGroup}));
    if (opt.bones_per_group) group_size = std::min(group_size, opt.bones_per_group);
    stats.bones = uint32_t(costs.size());
    stats.bricks = layout.bricks;

    slot_class = Buffer(ctx, layout.slot_class.size() * 4, MemoryUse::DeviceLocal, "voxel classes of the bricks");
    slot_class.upload(layout.slot_class);
    brick_class = Buffer(ctx, layout.brick_class.size() * 4, MemoryUse::DeviceLocal, "muscle class of the bricks");
    brick_class.upload(layout.brick_class);
    neighbor = Buffer(ctx, layout.neighbor.size() * 4, MemoryUse::DeviceLocal, "brick neighbour table");
    neighbor.upload(layout.neighbor);
    control = Buffer(ctx, kControlWords * 4, MemoryUse::HostVisible, "relaxation control words");
    costs_buf =
        Buffer(ctx, uint64_t(group_size) * (layout.classes + 1) * 16, MemoryUse::DeviceLocal, "step costs per bone");
    const uint64_t capacity = uint64_t(group_size) * layout.bricks;
    lists = Buffer(ctx, 2 * capacity * 4, MemoryUse::DeviceLocal, "active brick lists");
    stamps = Buffer(ctx, capacity * 4, MemoryUse::DeviceLocal, "active brick stamps");
    visits = Buffer(ctx, capacity * 4, MemoryUse::DeviceLocal, "brick visit flags");
    dist = Buffer(ctx, uint64_t(group_size) * per_bone, MemoryUse::DeviceLocal,
                  "distance fields of " + std::to_string(group_size) + " bones");
  }

  static void check_group_size(const ComputePipeline& p) {
    if (p.invocations_per_group() != kEntriesPerGroup)
      fail(ErrorKind::Internal, "the relaxation shaders and anatomic_distance_gpu.cpp disagree on the workgroup size");
  }

  // The relaxation kernel, with pruning (specialization constant PRUNE) when there are K-th labels to
  // prune against, made on first use: each variant costs a compilation (about 0.3 s on lavapipe), and a
  // solve uses only one.
  const ComputePipeline& relax() {
    const ComputePipeline*& p = kth_d ? relax_pruned : relax_plain;
    if (!p) {
      std::vector<uint32_t> spec = {uint32_t(neighbors)};
      if (kth_d) spec.push_back(1u);
      p = &ctx.pipeline(shaders::anatomic_distance_relax(), 9, sizeof(PassPush), spec);
      check_group_size(*p);
    }
    return *p;
  }

  uint32_t* control_words() const { return static_cast<uint32_t*>(control.mapped()); }

  // Step costs (uvec4 per bone and class, w unused), then per bone the cheapest step of each kind, for bones
  // [first, first + count). Returns the index of bone 0's cheapest steps (the passes' lower_bounds).
  uint32_t upload_costs(size_t first, uint32_t count) {
    const size_t bounds = size_t(count) * layout.classes;
    std::vector<uint32_t> cost_words((bounds + count) * 4, 0);
    for (uint32_t b = 0; b < count; ++b) {
      for (int k = 0; k < 3; ++k) cost_words[(bounds + b) * 4 + k] = kUnreached;
      for (uint32_t c = 0; c < layout.classes; ++c)
        for (int k = 0; k < 3; ++k) {
          const uint32_t x = costs[first + b][c][k];
          cost_words[(size_t(b) * layout.classes + c) * 4 + k] = x;
          cost_words[(bounds + b) * 4 + k] = std::min(cost_words[(bounds + b) * 4 + k], x);
        }
    }
    costs_buf.upload(cost_words);
    return uint32_t(bounds);
  }

  // The group's source slots (into `seeds`) and the first active list (into `lists`): the bricks
  // holding a source and their neighbours. Returns the number of source slots; `n0` the list's length.
  size_t upload_sources(size_t first, uint32_t count, uint32_t& n0) {
    const uint32_t nbricks = layout.bricks;
    std::vector<uint32_t> seed_index, initial;
    std::vector<uint8_t> listed(nbricks);
    for (uint32_t b = 0; b < count; ++b) {
      std::fill(listed.begin(), listed.end(), 0);
      for (uint32_t s : sources[first + b]) {
        const uint32_t slot = layout.slot_of_compact[s];
        seed_index.push_back(uint32_t(b * stride + slot));
        const uint32_t brick = slot / kBrickVoxels;
        for (int d = 0; d < 27; ++d) {
          const int32_t n = layout.neighbor[size_t(brick) * 27 + d];
          if (n >= 0 && !listed[n]) listed[n] = 1, initial.push_back(b * nbricks + uint32_t(n));
        }
      }
    }
    if (!seed_index.empty()) {
      if (seeds.size() < seed_index.size() * 4)
        seeds = Buffer(ctx, seed_index.size() * 4, MemoryUse::DeviceLocal, "source voxels");
      seeds.upload(seed_index);
    }
    if (!initial.empty()) lists.upload(initial);
    n0 = uint32_t(initial.size());
    first_entries = std::move(initial);
    return seed_index.size();
  }

  // Zeroed control words with the first pass's list length and indirect arguments.
  void reset_control(uint32_t n0) {
    uint32_t* ctl = control_words();
    std::memset(ctl, 0, kControlWords * 4);
    const uint32_t max_x = max_groups_x;
    ctl[kCtrlCount + 0] = n0;
    const uint32_t groups0 = (n0 + kEntriesPerGroup - 1) / kEntriesPerGroup;
    ctl[kCtrlArgs + 0] = std::min(groups0, max_x);
    ctl[kCtrlArgs + 1] = groups0 == 0 ? 1 : (groups0 + std::min(groups0, max_x) - 1) / std::min(groups0, max_x);
    ctl[kCtrlArgs + 2] = 1;
  }

  // Records the group's start: bone 0's field from the slot classes, copied to the other bones of the
  // group (unless `continued`: the fields are at their start already), the stamps cleared, the sources set
  // to 0.
  void record_start(CommandRecorder& rec, uint32_t count, size_t seed_slots) {
    const uint64_t dist_bytes = uint64_t(count) * stride * 4;
    if (!continued) {
      rec.dispatch(*init, {BufferRange(dist, 0, stride * 4), slot_class}, InitPush{uint32_t(stride)}, stride);
      rec.barrier();
      for (uint32_t b = 1; b < count; ++b) rec.copy(dist, dist, stride * 4, 0, b * stride * 4);
    }
    rec.fill(stamps, 0);
    rec.barrier();
    if (seed_slots > 0) {
      rec.dispatch(*seed, {BufferRange(dist, 0, dist_bytes), seeds}, SeedPush{uint32_t(seed_slots)}, seed_slots);
      rec.barrier();
    }
  }

  // Runs passes in batches (each batch one submission, its list lengths read back once) until no brick
  // is listed. `current`: the first pass's list length.
  void run_passes(CommandRecorder& rec, uint32_t count, uint32_t current, uint32_t bounds) {
    const uint32_t nbricks = layout.bricks;
    const uint64_t dist_bytes = uint64_t(count) * stride * 4;
    const uint32_t* ctl = control_words();
    uint32_t parity = 0, stamp = 1, batch = 8;
    uint64_t passes_here = 0;
    const PassPush base{0,
                        0,
                        nbricks,
                        layout.classes,
                        uint32_t(uint64_t(group_size) * nbricks),
                        local_iterations,
                        bounds,
                        continued ? 1u : 0u};
    while (current > 0) {
      rec.timestamp();
      for (uint32_t k = 0; k < batch; ++k) {
        PassPush push = base;
        push.parity = parity;
        push.stamp = ++stamp;
        const uint64_t args = (kCtrlArgs + 3 * parity) * 4;
        const BufferRange field(dist, 0, dist_bytes);
        const Buffer& kd = kth_d ? *kth_d : slot_class;  // unread without pruning
        rec.dispatch_indirect(relax(),
                              {field, slot_class, brick_class, costs_buf, neighbor, lists, control, visits, kd}, push,
                              control, args);
        rec.barrier();
        rec.dispatch_indirect(*mark, {field, costs_buf, neighbor, lists, stamps, control, visits}, push, control, args);
        rec.barrier();
        rec.dispatch(*finalize, {control}, FinalizePush{parity, max_groups_x, k}, 1);
        rec.barrier();
        parity ^= 1;
      }
      rec.timestamp();
      rec.submit_and_wait();
      stats.device_ms += rec.elapsed_ms();
      for (uint32_t k = 0; k < batch && current > 0; ++k) {
        stats.active_per_pass.push_back(current);
        stats.max_active = std::max(stats.max_active, current);
        ++stats.passes;
        ++passes_here;
        current = ctl[kCtrlHistory + k];
      }
      if (ctl[kCtrlOverflow])
        fail(ErrorKind::Bind, "an anatomic distance overflowed the 32-bit fixed point; lower the resolution or beta");
      if (passes_here > kMaxPasses) fail(ErrorKind::Internal, "GPU distance: the relaxation does not settle");
      if (after_batch) after_batch();
      batch = std::min(batch * 2, kHistory);
    }
  }

  // Solves bones [first, first + count) into `dist` (bone b - first at slots [(b - first) * stride, ...)).
  void solve_group(size_t first, uint32_t count) {
    const uint32_t bounds = upload_costs(first, count);
    uint32_t n0 = 0;
    const size_t seed_slots = upload_sources(first, count, n0);
    reset_control(n0);
    CommandRecorder rec(ctx);
    record_start(rec, count, seed_slots);
    if (n0 == 0) rec.submit_and_wait();  // no bone of the group has a source: only the fill
    run_passes(rec, count, n0, bounds);
    const uint32_t* ctl = control_words();
    stats.brick_visits += ctl[kCtrlVisitsTotal] + (uint64_t(ctl[kCtrlVisitsTotal + 1]) << 32) + n0;
    stats.voxel_updates += ctl[kCtrlUpdatesTotal] + (uint64_t(ctl[kCtrlUpdatesTotal + 1]) << 32);
    ++stats.bone_groups;
  }

  // Solves every group in turn and hands each to `done(first, count)` while its fields are in `dist`.
  void run(const std::function<void(size_t, uint32_t)>& done) {
    for (size_t first = 0; first < costs.size(); first += group_size) {
      const uint32_t count = uint32_t(std::min<size_t>(group_size, costs.size() - first));
      solve_group(first, count);
      done(first, count);
    }
  }
};

}  // namespace aiw::detail
