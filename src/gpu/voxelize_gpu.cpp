// GPU voxelization (voxelize_gpu.hpp): the host side of shaders/voxelize_*.comp. The host snaps the
// mesh and turns every test of src/cpu/voxelize_boundary.cpp and voxelize_interior.cpp into 32-bit
// integer records and, per slab, (triangle, column) work lists; the device runs the tests.
#include "gpu/voxelize_gpu.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "core/error.hpp"
#include "core/shared_constants.h"
#include "core/units.hpp"
#include "cpu/voxelize.hpp"
#include "shaders/registry.hpp"
#include "vk/vk_buffer.hpp"
#include "vk/vk_pipeline.hpp"

namespace aiw {
namespace {

constexpr int64_t W = kLatticeUnits;          // voxel width in lattice units
constexpr int64_t kHalf = kLatticeUnits / 2;  // voxel centre offset
// The record layouts (kBoundaryRecordWords, kCrossingRecordWords) are shared with the shaders:
// core/shared_constants.h.
constexpr uint64_t kMaxBatchItems = uint64_t(1) << 30;  // invocations per dispatch
constexpr uint64_t kSlabVoxels = uint64_t(1) << 19;     // most voxels of one slab by default

struct BoundaryPush {
  uint32_t entry_begin, entry_count, items;
  int32_t dim_x, dim_y, z0, z1;
};
struct CrossingPush {
  uint32_t entry_begin, entry_count, items;
  int32_t axis, mode, dim_a, z0, z1, dim_x, dim_y;
};
struct SweepPush {
  uint32_t columns;
  int32_t axis, dim_x, dim_y, depth;
};
struct ClearPush {
  uint32_t quads;
};
struct ClassifyPush {
  uint32_t cells;
  int32_t cells_x, cells_y, dim_x, dim_y, depth;
};

int64_t dot(const glm::i64vec3& a, const glm::i64vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
glm::i64vec3 cross(const glm::i64vec3& a, const glm::i64vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
bool is_zero(const glm::i64vec3& a) { return a.x == 0 && a.y == 0 && a.z == 0; }

// An int32 of a record; Error(Internal) if it does not fit (the bounds of voxelize_gpu.hpp say it does).
void put32(std::vector<int32_t>& words, int64_t v) {
  if (v < INT32_MIN || v > INT32_MAX) fail(ErrorKind::Internal, "GPU voxelizer: a record value exceeds 32 bits");
  words.push_back(int32_t(v));
}

// The axis and the interval [lo, hi] of s = axis . l over the voxels l (relative to the origin voxel)
// whose closed box [W l, W l + W] meets the slab tri_lo <= axis . p <= tri_hi (p relative to W o): the
// SAT interval test of triangle_overlaps_box, base + box_lo <= tri_hi and tri_lo <= base + box_hi with
// base = W s, divided by W exactly.
void put_axis(std::vector<int32_t>& words, const glm::i64vec3& axis, int64_t tri_lo, int64_t tri_hi) {
  int64_t box_lo = 0, box_hi = 0;
  for (int i = 0; i < 3; ++i) {
    box_lo += std::min<int64_t>(0, axis[i] * W);
    box_hi += std::max<int64_t>(0, axis[i] * W);
  }
  for (int i = 0; i < 3; ++i) put32(words, axis[i]);
  put32(words, ceil_div(tri_lo - box_hi, W));
  put32(words, floor_div(tri_hi - box_lo, W));
}

// The plane m.p = d through a triangle that mark_triangle enumerates along (containing_plane in
// voxelize_boundary.cpp): the normal, or for a zero-area triangle a plane through its segment/point.
void containing_plane(const LatticeTriangle& t, glm::i64vec3& m, int64_t& d) {
  m = cross(t.v[1] - t.v[0], t.v[2] - t.v[0]);
  if (is_zero(m)) {
    glm::i64vec3 dir(0);
    for (int i = 0; i < 3; ++i) {
      const glm::i64vec3 e = t.v[(i + 1) % 3] - t.v[i];
      if (dot(e, e) > dot(dir, dir)) dir = e;
    }
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::llabs(dir[i]) < std::llabs(dir[k])) k = i;
    glm::i64vec3 unit(0);
    unit[k] = 1;
    m = is_zero(dir) ? glm::i64vec3(0, 0, 1) : cross(dir, unit);
  }
  d = dot(m, t.v[0]);
}

// A (triangle, column) work list, cut into batches of at most max_batch_items invocations
// (shaders/include/voxelize_work.glsl), in groups (one per slab) that never share a batch.
struct WorkList {
  struct Batch {
    uint32_t begin = 0, count = 0;
    uint64_t items = 0;
  };
  struct Group {
    size_t first = 0, end = 0;  // batches [first, end)
  };
  std::vector<uint32_t> entries;  // 4 words per entry
  std::vector<Batch> batches;
  std::vector<Group> groups;
  uint64_t items = 0;
  uint64_t max_batch_items = kMaxBatchItems;

  void begin_group() { groups.push_back({batches.size(), batches.size()}); }
  void add(uint32_t record, int64_t lo_u, int64_t lo_w, int64_t n_u, int64_t n_w) {
    if (n_u <= 0 || n_w <= 0) return;
    const uint64_t n = uint64_t(n_u) * uint64_t(n_w);
    Group& g = groups.back();
    if (g.end == g.first || batches.back().items + n > max_batch_items) {
      batches.push_back({uint32_t(entries.size() / 4), 0, 0});
      g.end = batches.size();
    }
    Batch& b = batches.back();
    entries.insert(entries.end(), {uint32_t(b.items), record, uint32_t(lo_u) | (uint32_t(lo_w) << 16), uint32_t(n_u)});
    ++b.count;
    b.items += n;
    items += n;
  }
};

// Voxel index range [lo, hi] whose closed extent meets [a, b], clamped to the grid (voxel_range).
void voxel_range(int64_t a, int64_t b, int dim, int64_t& lo, int64_t& hi) {
  lo = std::max<int64_t>(0, ceil_div(a, W) - 1);
  hi = std::min<int64_t>(dim - 1, floor_div(b, W));
}

// Column index range [lo, hi] whose centres lie in [a, b], clamped to [0, dim) (centre_range).
void centre_range(int64_t a, int64_t b, int64_t dim, int64_t& lo, int64_t& hi) {
  lo = std::max<int64_t>(0, ceil_div(a - kHalf, W));
  hi = std::min<int64_t>(dim - 1, floor_div(b - kHalf, W));
}

// Stage 1a's records, one per triangle that reaches the grid, and what the slabs' work lists need.
struct BoundaryTriangles {
  std::vector<int32_t> records;
  struct Range {
    int c;
    int64_t lo[3], hi[3];  // candidate voxels per axis (grid voxels)
  };
  std::vector<Range> ranges;  // per record
};

// The record of one triangle (voxelize_boundary.comp): c, axis count, lo_c, hi_c, o, pad, the plane,
// the axes; every axis and interval relative to the origin voxel o (bounds in voxelize_gpu.hpp).
void boundary_record(const LatticeTriangle& t, const BoundaryTriangles::Range& r, std::vector<int32_t>& rec) {
  const glm::i64vec3 lo = glm::min(t.v[0], glm::min(t.v[1], t.v[2]));
  const glm::i64vec3 hi = glm::max(t.v[0], glm::max(t.v[1], t.v[2]));
  glm::i64vec3 o;
  for (int i = 0; i < 3; ++i) o[i] = floor_div(lo[i] + hi[i], 2 * W);
  const LatticeTriangle local = {{t.v[0] - W * o, t.v[1] - W * o, t.v[2] - W * o}};
  glm::i64vec3 m;
  int64_t d;
  containing_plane(local, m, d);
  if (m[r.c] < 0) m = -m, d = -d;
  const size_t header = rec.size();
  rec.insert(rec.end(), {r.c, 0, int32_t(r.lo[r.c]), int32_t(r.hi[r.c])});
  for (int i = 0; i < 3; ++i) put32(rec, o[i]);
  rec.push_back(0);
  put_axis(rec, m, d, d);  // the plane: its voxels are the candidates
  int32_t axes = 0;
  auto add_axis = [&](const glm::i64vec3& axis) {
    if (is_zero(axis)) return;  // never separates
    const int64_t p0 = dot(axis, local.v[0]), p1 = dot(axis, local.v[1]), p2 = dot(axis, local.v[2]);
    put_axis(rec, axis, std::min({p0, p1, p2}), std::max({p0, p1, p2}));
    ++axes;
  };
  const glm::i64vec3 e[3] = {local.v[1] - local.v[0], local.v[2] - local.v[1], local.v[0] - local.v[2]};
  add_axis(cross(e[0], e[1]));
  for (const auto& edge : e)
    for (int k = 0; k < 3; ++k) {
      glm::i64vec3 unit(0);
      unit[k] = 1;
      add_axis(cross(edge, unit));
    }
  static_assert(kBoundaryRecordPlane == 8 && kBoundaryRecordAxes == 13, "the header above, then the plane");
  rec[header + 1] = axes;
  rec.resize(header + kBoundaryRecordWords, 0);
}

BoundaryTriangles prepare_boundary(const GridSpec& grid, const std::vector<LatticeTriangle>& tris) {
  BoundaryTriangles out;
  for (const LatticeTriangle& t : tris) {
    const glm::i64vec3 lo = glm::min(t.v[0], glm::min(t.v[1], t.v[2]));
    const glm::i64vec3 hi = glm::max(t.v[0], glm::max(t.v[1], t.v[2]));
    BoundaryTriangles::Range r;
    bool empty = false;
    for (int i = 0; i < 3; ++i) {
      voxel_range(lo[i], hi[i], grid.dims[i], r.lo[i], r.hi[i]);
      empty = empty || r.lo[i] > r.hi[i];
    }
    if (empty) continue;
    glm::i64vec3 m;
    int64_t d;
    containing_plane(t, m, d);
    r.c = 0;
    for (int i = 1; i < 3; ++i)
      if (std::llabs(m[i]) > std::llabs(m[r.c])) r.c = i;
    boundary_record(t, r, out.records);
    out.ranges.push_back(r);
  }
  return out;
}

// Stage 1b's per-axis data: the records of the triangles not edge-on to the axis, and their column
// ranges and range of crossing voxels k (for the slabs' work lists).
struct AxisTriangles {
  std::vector<int32_t> records;
  struct Range {
    int64_t lo_u, hi_u, lo_w, hi_w;  // columns whose centres lie in the projection's box
    int64_t k_lo, k_hi;              // the crossing voxels k that its heights allow, clamped below at 0
  };
  std::vector<Range> ranges;  // per record
};

// Records of kCrossingRecordWords ints, as voxelize_crossings.comp reads them: the projected vertices (6),
// heights relative to 64 k0 (3), k0, the orientation sign, twice the area.
AxisTriangles prepare_axis(const GridSpec& grid, const std::vector<LatticeTriangle>& tris, int a) {
  AxisTriangles out;
  const int u = (a + 1) % 3, w = (a + 2) % 3;
  for (const LatticeTriangle& t : tris) {
    int64_t p[3][2], h[3];
    for (int i = 0; i < 3; ++i) p[i][0] = t.v[i][u], p[i][1] = t.v[i][w], h[i] = t.v[i][a];
    int64_t area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    if (area == 0) continue;
    const int32_t sign = area < 0 ? 1 : -1;
    if (area < 0) {
      std::swap(p[1], p[2]);
      std::swap(h[1], h[2]);
      area = -area;
    }
    AxisTriangles::Range r;
    centre_range(std::min({p[0][0], p[1][0], p[2][0]}), std::max({p[0][0], p[1][0], p[2][0]}), grid.dims[u], r.lo_u,
                 r.hi_u);
    centre_range(std::min({p[0][1], p[1][1], p[2][1]}), std::max({p[0][1], p[1][1], p[2][1]}), grid.dims[w], r.lo_w,
                 r.hi_w);
    if (r.lo_u > r.hi_u || r.lo_w > r.hi_w) continue;
    const int64_t h_lo = std::min({h[0], h[1], h[2]}), h_hi = std::max({h[0], h[1], h[2]});
    const int64_t k0 = floor_div(h_lo, W);
    r.k_lo = std::max<int64_t>(0, floor_div(h_lo - kHalf, W) + 1);
    r.k_hi = std::max<int64_t>(0, floor_div(h_hi - kHalf, W) + 1);
    for (int i = 0; i < 3; ++i) put32(out.records, p[i][0]), put32(out.records, p[i][1]);
    for (int i = 0; i < 3; ++i) put32(out.records, h[i] - W * k0);
    put32(out.records, k0);
    out.records.push_back(sign);
    put32(out.records, area);
    out.ranges.push_back(r);
  }
  return out;
}

// A device-local buffer of at least 16 bytes holding `words` (uploaded when not empty).
template <class T>
Buffer upload_words(VulkanContext& ctx, const std::vector<T>& words, const std::string& name, uint64_t& bytes_held) {
  const uint64_t bytes = std::max<uint64_t>(16, words.size() * sizeof(T));
  if (bytes > ctx.info().max_storage_buffer_range)
    fail(ErrorKind::Device, "the GPU voxelizer's " + name + " need " + mib(bytes) +
                                ", more than the device binds at once (" + mib(ctx.info().max_storage_buffer_range) +
                                "); the mesh has too many triangles for it: "
                                "voxelize on the CPU");
  Buffer b(ctx, bytes, MemoryUse::DeviceLocal, name);
  b.upload(words);
  bytes_held += bytes;
  return b;
}

// The per-slab work lists of every slab, built on the host before anything runs.
struct SlabWork {
  int depth = 0;
  std::vector<int> z0;  // per slab
  WorkList boundary, crossing[3], z_totals;
};

SlabWork plan_slabs(const GridSpec& grid, const BoundaryTriangles& bt, const AxisTriangles (&at)[3], int depth,
                    uint64_t batch_items) {
  SlabWork s;
  s.depth = depth;
  for (WorkList* l : {&s.boundary, &s.crossing[0], &s.crossing[1], &s.crossing[2], &s.z_totals})
    if (batch_items) l->max_batch_items = batch_items;
  s.z_totals.begin_group();
  for (size_t r = 0; r < at[2].ranges.size(); ++r) {
    const auto& q = at[2].ranges[r];
    s.z_totals.add(uint32_t(r), q.lo_u, q.lo_w, q.hi_u - q.lo_u + 1, q.hi_w - q.lo_w + 1);
  }
  for (int z0 = 0; z0 < grid.dims.z; z0 += depth) {
    const int64_t z1 = std::min(grid.dims.z, z0 + depth);
    s.z0.push_back(z0);
    s.boundary.begin_group();
    for (size_t r = 0; r < bt.ranges.size(); ++r) {
      const auto& q = bt.ranges[r];
      int64_t lo[3] = {q.lo[0], q.lo[1], q.lo[2]}, hi[3] = {q.hi[0], q.hi[1], q.hi[2]};
      lo[2] = std::max<int64_t>(lo[2], z0);
      hi[2] = std::min<int64_t>(hi[2], z1 - 1);
      if (lo[2] > hi[2]) continue;
      const int u = (q.c + 1) % 3, w = (q.c + 2) % 3;
      s.boundary.add(uint32_t(r), lo[u], lo[w], hi[u] - lo[u] + 1, hi[w] - lo[w] + 1);
    }
    // x: columns (y, z); y: columns (z, x) — z restricted to the slab. z: whole columns, k in the slab.
    for (int a = 0; a < 3; ++a) {
      s.crossing[a].begin_group();
      for (size_t r = 0; r < at[a].ranges.size(); ++r) {
        const auto& q = at[a].ranges[r];
        int64_t lo_u = q.lo_u, hi_u = q.hi_u, lo_w = q.lo_w, hi_w = q.hi_w;
        if (a == 0) lo_w = std::max<int64_t>(lo_w, z0), hi_w = std::min<int64_t>(hi_w, z1 - 1);
        if (a == 1) lo_u = std::max<int64_t>(lo_u, z0), hi_u = std::min<int64_t>(hi_u, z1 - 1);
        if (a == 2 && (q.k_hi < z0 || q.k_lo >= z1)) continue;
        s.crossing[a].add(uint32_t(r), lo_u, lo_w, hi_u - lo_u + 1, hi_w - lo_w + 1);
      }
    }
  }
  return s;
}

// The device side: pipelines and buffers for one grid, and one slab at a time.
struct SlabVoxelizer {
  VulkanContext& ctx;
  const GridSpec& grid;
  const SlabWork& work;
  GpuVoxelizeStats& st;
  const ComputePipeline *boundary, *crossings, *sweep, *classify, *clear;
  Buffer boundary_records, axis_records[3], boundary_entries, crossing_entries[3], z_total_entries;
  Buffer bits, votes, delta, total, z_total, z_carry, masks;

  SlabVoxelizer(VulkanContext& c, const GridSpec& g, const BoundaryTriangles& bt, const AxisTriangles (&at)[3],
                const SlabWork& w, GpuVoxelizeStats& stats)
      : ctx(c), grid(g), work(w), st(stats) {
    boundary = &ctx.pipeline(shaders::voxelize_boundary(), 3, sizeof(BoundaryPush));
    crossings = &ctx.pipeline(shaders::voxelize_crossings(), 4, sizeof(CrossingPush));
    sweep = &ctx.pipeline(shaders::voxelize_sweep(), 4, sizeof(SweepPush));
    classify = &ctx.pipeline(shaders::voxelize_classify(), 3, sizeof(ClassifyPush));
    clear = &ctx.pipeline(shaders::voxelize_clear(), 1, sizeof(ClearPush));
    uint64_t& held = st.device_bytes;
    boundary_records = upload_words(ctx, bt.records, "boundary records", held);
    boundary_entries = upload_words(ctx, work.boundary.entries, "boundary work list", held);
    for (int a = 0; a < 3; ++a) {
      axis_records[a] = upload_words(ctx, at[a].records, "crossing records of axis " + std::to_string(a), held);
      crossing_entries[a] = upload_words(ctx, work.crossing[a].entries, "crossing work list", held);
    }
    z_total_entries = upload_words(ctx, work.z_totals.entries, "crossing work list", held);
    const uint64_t layer = uint64_t(g.dims.x) * uint64_t(g.dims.y), voxels = layer * uint64_t(work.depth);
    const uint64_t columns = uint64_t(std::max(g.dims.x, g.dims.y)) * uint64_t(work.depth);
    const uint64_t cells = cells_of(work.depth);
    auto make = [&](Buffer& b, uint64_t bytes, const char* name) {
      b = Buffer(ctx, std::max<uint64_t>(16, (bytes + 15) / 16 * 16), MemoryUse::DeviceLocal, name);
      held += b.size();
    };
    make(bits, (voxels + 31) / 32 * 4, "boundary bits of a slab");
    make(votes, (voxels + 15) / 16 * 4, "interior votes of a slab");
    make(delta, voxels * 4, "winding deltas of a slab");
    make(total, columns * 4, "winding totals of a slab's columns");
    make(z_total, layer * 4, "winding totals of the z columns");
    make(z_carry, layer * 4, "winding of the z columns");
    make(masks, cells * 16, "brick masks of a slab");
  }

  uint64_t cells_of(int depth) const {
    const glm::ivec3 c = (glm::ivec3(grid.dims.x, grid.dims.y, depth) + (kVoxelBrick - 1)) / kVoxelBrick;
    return uint64_t(c.x) * uint64_t(c.y) * uint64_t(c.z);
  }

  void crossing_batches(CommandRecorder& rec, const WorkList& list, size_t group, const Buffer& entries, int a,
                        int mode, int z0, int z1, const BufferRange& delta_range, const BufferRange& total_range) {
    const WorkList::Group& g = list.groups[group];
    for (size_t i = g.first; i < g.end; ++i) {
      const WorkList::Batch& b = list.batches[i];
      const CrossingPush push{b.begin, b.count, uint32_t(b.items), a,          mode, grid.dims[a],
                              z0,      z1,      grid.dims.x,       grid.dims.y};
      rec.dispatch(*crossings, {entries, axis_records[a], delta_range, total_range}, push, b.items);
      rec.barrier();
      ++st.dispatches;
    }
  }

  // Zeroes the first `bytes` of b, rounded up to 16 (every buffer's size is a multiple of 16; no barrier).
  void zero(CommandRecorder& rec, const Buffer& b, uint64_t bytes) {
    const uint64_t quads = (bytes + 15) / 16;
    rec.dispatch(*clear, {BufferRange(b, 0, quads * 16)}, ClearPush{uint32_t(quads)}, quads);
    ++st.dispatches;
  }

  // Clears what the sweeps then keep clear (deltas, slab totals), and the z columns: their totals over
  // the whole grid (mode 2) and their carried winding.
  void start(CommandRecorder& rec) {
    zero(rec, delta, delta.size());
    zero(rec, total, total.size());
    zero(rec, z_total, z_total.size());
    zero(rec, z_carry, z_carry.size());
    rec.barrier();
    crossing_batches(rec, work.z_totals, 0, z_total_entries, 2, 2, 0, grid.dims.z, BufferRange(delta),
                     BufferRange(z_total));
  }

  // Records slab s: boundary, the three axes' crossings and sweeps, classification into `masks`.
  void record_slab(CommandRecorder& rec, size_t s) {
    const int z0 = work.z0[s], depth = std::min(work.depth, grid.dims.z - z0), z1 = z0 + depth;
    const uint64_t layer = uint64_t(grid.dims.x) * uint64_t(grid.dims.y), voxels = layer * uint64_t(depth);
    zero(rec, bits, (voxels + 31) / 32 * 4);
    zero(rec, votes, (voxels + 15) / 16 * 4);
    rec.barrier();
    const WorkList::Group& g = work.boundary.groups[s];
    for (size_t i = g.first; i < g.end; ++i) {
      const WorkList::Batch& b = work.boundary.batches[i];
      rec.dispatch(*boundary, {boundary_entries, boundary_records, bits},
                   BoundaryPush{b.begin, b.count, uint32_t(b.items), grid.dims.x, grid.dims.y, z0, z1}, b.items);
      rec.barrier();
      ++st.dispatches;
    }
    const BufferRange delta_range(delta, 0, voxels * 4);
    for (int a = 0; a < 3; ++a) {
      const uint64_t columns = a == 0 ? uint64_t(grid.dims.y) * depth : a == 1 ? uint64_t(grid.dims.x) * depth : layer;
      const BufferRange totals = a == 2 ? BufferRange(z_total) : BufferRange(total, 0, columns * 4);
      crossing_batches(rec, work.crossing[a], s, crossing_entries[a], a, a == 2 ? 1 : 0, z0, z1, delta_range, totals);
      rec.dispatch(*sweep, {delta_range, totals, BufferRange(votes, 0, (voxels + 15) / 16 * 4), z_carry},
                   SweepPush{uint32_t(columns), a, grid.dims.x, grid.dims.y, depth}, columns);
      rec.barrier();
      ++st.dispatches;
    }
    const glm::ivec3 cells = (glm::ivec3(grid.dims.x, grid.dims.y, depth) + (kVoxelBrick - 1)) / kVoxelBrick;
    const uint64_t n = cells_of(depth);
    rec.dispatch(*classify,
                 {BufferRange(bits, 0, (voxels + 31) / 32 * 4), BufferRange(votes, 0, (voxels + 15) / 16 * 4),
                  BufferRange(masks, 0, n * 16)},
                 ClassifyPush{uint32_t(n), cells.x, cells.y, grid.dims.x, grid.dims.y, depth}, n);
    ++st.dispatches;
  }

  // Appends slab s's bricks (read back from `masks`) to `out`.
  void append_slab(size_t s, VoxelBricks& out) const {
    const int depth = std::min(work.depth, grid.dims.z - work.z0[s]);
    const uint64_t n = cells_of(depth);
    const std::vector<uint32_t> m = masks.download_vector<uint32_t>(size_t(n) * 4);
    const int64_t first_cell = int64_t(work.z0[s] / kVoxelBrick) * out.cells.x * out.cells.y;
    for (uint64_t c = 0; c < n; ++c) {
      const uint64_t bnd = m[4 * c] | (uint64_t(m[4 * c + 1]) << 32),
                     inr = m[4 * c + 2] | (uint64_t(m[4 * c + 3]) << 32);
      out.append(first_cell + int64_t(c), bnd, inr);
    }
  }
};

// The whole voxelization on `grid` for triangles already on its lattice. Fills st except wall_ms.
VoxelBricks voxelize_lattice(VulkanContext& ctx, const GridSpec& grid, const std::vector<LatticeTriangle>& tris,
                             const detail::GpuVoxelizeTuning& tuning, GpuVoxelizeStats& st,
                             const std::function<void(double)>& progress) {
  check_lattice_bounds(grid, tris);
  for (const LatticeTriangle& t : tris)
    for (int i = 0; i < 3; ++i)
      if (std::max({t.v[0][i], t.v[1][i], t.v[2][i]}) - std::min({t.v[0][i], t.v[1][i], t.v[2][i]}) >
          kMaxTriangleExtent)
        fail(ErrorKind::Internal,
             "GPU voxelizer: a triangle is larger than kMaxTriangleExtent; snap it with snap_triangles");
  st.triangles = uint32_t(tris.size());
  const VoxelizerNeed need = voxelizer_need(grid, ctx.info().max_storage_buffer_range, tuning.slab_voxels);
  if (need.binding > ctx.info().max_storage_buffer_range)
    fail(ErrorKind::Device, "a voxel grid of " + std::to_string(grid.dims.x) + "x" + std::to_string(grid.dims.y) + "x" +
                                std::to_string(grid.dims.z) +
                                " is too large for the GPU voxelizer on this device (one "
                                "brick layer needs " +
                                mib(need.binding) + " in one binding, the device binds " +
                                mib(ctx.info().max_storage_buffer_range) +
                                "); lower the resolution or voxelize on the CPU");

  const BoundaryTriangles bt = prepare_boundary(grid, tris);
  const AxisTriangles at[3] = {prepare_axis(grid, tris, 0), prepare_axis(grid, tris, 1), prepare_axis(grid, tris, 2)};
  const SlabWork work = plan_slabs(grid, bt, at, int(need.slab_depth), tuning.batch_items);
  st.boundary_columns = work.boundary.items;
  st.crossing_columns = work.crossing[0].items + work.crossing[1].items + work.crossing[2].items + work.z_totals.items;
  st.slabs = uint32_t(work.z0.size());
  st.slab_depth = uint32_t(work.depth);

  SlabVoxelizer dev(ctx, grid, bt, at, work, st);
  VoxelBricks out(grid);
  CommandRecorder rec(ctx);
  for (size_t s = 0; s < work.z0.size(); ++s) {
    rec.timestamp();
    if (s == 0) dev.start(rec);
    dev.record_slab(rec, s);
    rec.timestamp();
    rec.submit_and_wait();
    st.device_ms += rec.elapsed_ms();
    dev.append_slab(s, out);
    if (progress) progress(double(s + 1) / double(work.z0.size()));
  }
  return out;
}

}  // namespace

VoxelizerNeed voxelizer_need(const GridSpec& g, uint64_t max_binding, uint64_t slab_voxels) {
  VoxelizerNeed n;
  const uint64_t layer = uint64_t(g.dims.x) * uint64_t(g.dims.y);
  n.slab_depth = uint32_t(slab_depth(g.dims, slab_voxels ? slab_voxels : std::min(kSlabVoxels, max_binding / 4)));
  const uint64_t voxels = layer * n.slab_depth, columns = uint64_t(std::max(g.dims.x, g.dims.y)) * n.slab_depth;
  n.binding = std::max(voxels * 4, layer * 4);
  // boundary bits + votes (3 bits), deltas (32), brick masks (2), column totals, the z columns
  n.total =
      (voxels + 31) / 32 * 4 + (voxels + 15) / 16 * 4 + voxels * 4 + voxels / 4 + 16 + columns * 4 + 2 * layer * 4;
  return n;
}

VoxelBricks detail::voxelize_bricks_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                        const GpuVoxelizeTuning& tuning, GpuVoxelizeStats* stats,
                                        const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  GpuVoxelizeStats local;
  GpuVoxelizeStats& st = stats ? *stats : local;
  st = {};
  VoxelBricks out = voxelize_lattice(ctx, grid, snap_triangles(grid, mesh), tuning, st, progress);
  st.wall_ms = ms_since(t0);
  return out;
}

WindowOccupancy detail::voxelize_occupancy_window_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                                      const GpuVoxelizeTuning& tuning, GpuVoxelizeStats* stats) {
  // Only the mesh's window of the grid, as the CPU's voxelize_occupancy_window.
  const auto t0 = std::chrono::steady_clock::now();
  GpuVoxelizeStats local;
  GpuVoxelizeStats& st = stats ? *stats : local;
  st = {};
  const GridWindow w = mesh_window(grid, snap_triangles(grid, mesh));
  WindowOccupancy out;
  if (!w.empty()) {
    out.first = w.first;
    out.dims = w.grid.dims;
    const std::vector<VoxelClass> cls = voxelize_lattice(ctx, w.grid, w.triangles, tuning, st, {}).dense();
    out.values.resize(cls.size());
    for (size_t i = 0; i < cls.size(); ++i) out.values[i] = cls[i] != VoxelClass::Exterior ? 1 : 0;
  }
  st.wall_ms = ms_since(t0);
  return out;
}

std::string GpuVoxelizeStats::summary() const {
  std::ostringstream s;
  s << triangles << " triangles: " << boundary_columns << " boundary columns, " << crossing_columns
    << " crossing columns in " << slabs << " slabs of " << slab_depth << " layers, " << dispatches << " dispatches, "
    << mib(device_bytes) << " of device memory, " << device_ms << " ms on the device, " << wall_ms << " ms in all";
  return s.str();
}

VoxelBricks voxelize_skin_bricks_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& skin,
                                     GpuVoxelizeStats* stats, const std::function<void(double)>& progress) {
  return detail::voxelize_bricks_gpu(ctx, grid, skin, {}, stats, progress);
}

std::vector<VoxelClass> voxelize_skin_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& skin,
                                          GpuVoxelizeStats* stats) {
  return voxelize_skin_bricks_gpu(ctx, grid, skin, stats).dense();
}

WindowOccupancy voxelize_occupancy_window_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                              GpuVoxelizeStats* stats) {
  return detail::voxelize_occupancy_window_gpu(ctx, grid, mesh, {}, stats);
}

std::vector<uint8_t> voxelize_occupancy_gpu(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                            GpuVoxelizeStats* stats) {
  return voxelize_occupancy_window_gpu(ctx, grid, mesh, stats).whole(grid);
}

}  // namespace aiw
