// K nearest bones per voxel by per-bone Dijkstra with pruning (nearest_bones_pruned.hpp).
#include "cpu/nearest_bones_pruned.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "cpu/pruning_order.hpp"

namespace aiw {
namespace {

constexpr uint64_t kEmpty = std::numeric_limits<uint64_t>::max();

// A label as one word: (distance, bone) in lexicographic order is the order of the words.
uint64_t key(uint32_t d, uint32_t bone) { return (uint64_t(d) << 16) | bone; }

template <class T>
T load(T& x) {
  return std::atomic_ref<T>(x).load(std::memory_order_relaxed);
}
template <class T>
void store(T& x, T value) {
  std::atomic_ref<T>(x).store(value, std::memory_order_relaxed);
}

// The K best finished labels of every voxel (sorted words, kEmpty for an empty slot) and, per voxel, the
// distance of its K-th best: the one 4-byte read that decides most pruning tests. One worker inserts at a
// time (under a lock) while the others read the K-th label (relaxed atomics): a reader sees the K-th best
// of the labels finished before or after the insert, and either is a valid bound to prune by.
struct Rows {
  int k;
  std::vector<uint64_t> slot;  // [voxel * k + i]
  std::vector<uint32_t> kth;   // [voxel]: distance of slot[voxel * k + k - 1], kUnreached while not full

  Rows(size_t voxels, int k_) : k(k_), slot(voxels * size_t(k_), kEmpty), kth(voxels, kUnreached) {}

  // Whether label (d, bone) is strictly ahead of the voxel's K-th finished label (or the voxel holds fewer).
  bool admits(uint32_t v, uint32_t d, uint32_t bone) {
    const uint32_t kd = load(kth[v]);
    return d < kd || (d == kd && key(d, bone) < load(slot[size_t(v) * size_t(k) + size_t(k) - 1]));
  }

  void insert(uint32_t v, uint64_t word) {
    uint64_t* s = &slot[size_t(v) * size_t(k)];
    if (word >= s[k - 1]) return;
    int i = k - 1;
    for (; i > 0 && s[i - 1] > word; --i) store(s[i], s[i - 1]);
    store(s[i], word);
    if (s[k - 1] != kEmpty) store(kth[v], uint32_t(s[k - 1] >> 16));
  }
};

struct Settled {
  uint32_t v, d;
};

// One worker's Dijkstra state, reused bone after bone: distances and settled marks reset through the voxels
// touched.
struct PrunedDijkstra {
  const DistanceProblem& p;
  const std::vector<std::array<uint32_t, 3>>& costs;
  std::vector<uint32_t> dist;
  std::vector<uint8_t> done;
  std::vector<uint32_t> touched;
  std::vector<std::vector<uint32_t>> bucket;
  std::vector<Settled> settled;  // the voxels the last bone settled, with their distances
  size_t queued = 0;

  PrunedDijkstra(const DistanceProblem& problem, const std::vector<std::array<uint32_t, 3>>& c)
      : p(problem), costs(c), dist(problem.graph->size(), kUnreached), done(problem.graph->size(), 0) {
    uint32_t max_cost = 0;
    for (const auto& x : costs) max_cost = std::max({max_cost, x[0], x[1], x[2]});
    bucket.resize(max_cost / kDistanceUnits + 2);
  }

  // Offers distance nd of `bone` to voxel w: queued unless no better than what w holds or pruned by w's K-th
  // finished label. A pruned offer is remembered in dist (never queued, so never settled): a longer one
  // would be pruned too, and is then refused by the first test without reading the rows.
  void offer(uint32_t w, uint32_t nd, uint32_t bone, Rows& rows) {
    if (nd >= dist[w]) return;
    if (dist[w] == kUnreached) touched.push_back(w);
    dist[w] = nd;
    if (!rows.admits(w, nd, bone)) return;
    bucket[(nd / kDistanceUnits) % bucket.size()].push_back(w);
    ++queued;
  }

  void settle_bucket(std::vector<uint32_t>& current, uint64_t level, uint32_t bone, Rows& rows) {
    const TraversalGraph& g = *p.graph;
    const auto& offs = neighbor_offsets(p.neighbors);
    int32_t nbr[26];
    for (uint32_t u : current) {
      if (done[u] || dist[u] / kDistanceUnits != level) continue;  // settled, or stale entry
      done[u] = 1;
      const uint32_t d = dist[u];
      settled.push_back({u, d});
      g.neighbors(u, p.neighbors, nbr);
      for (size_t n = 0; n < offs.size(); ++n) {
        const int32_t w = nbr[n];
        if (w < 0 || done[w]) continue;
        const uint64_t nd = uint64_t(d) + costs[g.muscle_class[w]][offs[n].kind];
        if (nd >= kUnreached)
          fail(ErrorKind::Bind, "an anatomic distance overflowed the 32-bit fixed point; lower the resolution or beta");
        offer(uint32_t(w), uint32_t(nd), bone, rows);
      }
    }
  }

  // Dijkstra of `bone` (bucket queue, as anatomic_distance_dijkstra) that enters no voxel where K finished
  // labels are ahead of it; fills `settled`.
  void solve(uint32_t bone, Rows& rows) {
    settled.clear();
    for (uint32_t s : p.sources[bone]) {
      if (s >= dist.size()) fail(ErrorKind::Internal, "source voxel index out of range");
      offer(s, 0, bone, rows);
    }
    const bool sort_buckets = p.graph->spec.count() >= p.sort_buckets_from_voxels;
    std::vector<uint32_t> current;
    for (uint64_t level = 0; queued > 0; ++level) {
      current.swap(bucket[level % bucket.size()]);
      queued -= current.size();
      if (sort_buckets) std::sort(current.begin(), current.end());
      settle_bucket(current, level, bone, rows);
      current.clear();
    }
    for (uint32_t v : touched) dist[v] = kUnreached, done[v] = 0;
    touched.clear();
  }
};

NearestBones to_nearest(const Rows& rows) {
  NearestBones out;
  out.k = rows.k;
  out.distance.resize(rows.slot.size());
  out.bone.resize(rows.slot.size());
  for (size_t i = 0; i < rows.slot.size(); ++i) {
    const uint64_t w = rows.slot[i];
    out.distance[i] = w == kEmpty ? kUnreached : uint32_t(w >> 16);
    out.bone[i] = w == kEmpty ? kNoBone : uint16_t(w & 0xFFFF);
  }
  return out;
}

// Worker states, one per thread at most, handed from bone to bone.
class WorkerPool {
 public:
  WorkerPool(const DistanceProblem& p, const std::vector<std::array<uint32_t, 3>>& costs) : p_(p), costs_(costs) {}
  std::unique_ptr<PrunedDijkstra> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return std::make_unique<PrunedDijkstra>(p_, costs_);
    auto w = std::move(free_.back());
    free_.pop_back();
    return w;
  }
  void give(std::unique_ptr<PrunedDijkstra> w) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(w));
  }

 private:
  const DistanceProblem& p_;
  const std::vector<std::array<uint32_t, 3>>& costs_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<PrunedDijkstra>> free_;
};

}  // namespace

namespace {

// The K best labels of every voxel among the bones of `group` (nearest_bones_pruned_in_group's, as rows).
Rows solve_group_rows(const DistanceProblem& p, const std::vector<uint32_t>& group, int k, int threads,
                      const NearestProgress& progress) {
  check_metric_group(p, group, k);
  const std::vector<uint32_t> order = pruning_order(p, group, k);
  Rows rows(p.graph->size(), k);
  WorkerPool pool(p, p.class_costs[group[0]]);
  std::mutex insert_mutex;
  std::atomic<size_t> finished{0};
  // Bones are taken in order; each prunes against the bones finished so far (by any worker).
  parallel_for(order.size(), std::max(1, threads), [&](size_t i) {
    std::unique_ptr<PrunedDijkstra> w = pool.take();
    w->solve(order[i], rows);
    {
      std::lock_guard<std::mutex> lock(insert_mutex);
      for (const Settled& s : w->settled) rows.insert(s.v, key(s.d, order[i]));
    }
    pool.give(std::move(w));
    if (progress) progress(double(++finished) / double(order.size()));
  });
  return rows;
}

// Rows `at` of `rows` (-1: an empty row); adds each label's bone to `reached` (every voxel's rows).
NearestBones rows_at(const Rows& rows, const std::vector<int32_t>& at, std::vector<int64_t>& reached) {
  const size_t k = size_t(rows.k);
  for (uint64_t w : rows.slot)
    if (w != kEmpty) ++reached[w & 0xFFFF];
  NearestBones out;
  out.k = rows.k;
  out.distance.assign(at.size() * k, kUnreached);
  out.bone.assign(at.size() * k, kNoBone);
  for (size_t v = 0; v < at.size(); ++v) {
    if (at[v] < 0) continue;
    for (size_t i = 0; i < k; ++i) {
      const uint64_t w = rows.slot[size_t(at[v]) * k + i];
      out.distance[v * k + i] = w == kEmpty ? kUnreached : uint32_t(w >> 16);
      out.bone[v * k + i] = w == kEmpty ? kNoBone : uint16_t(w & 0xFFFF);
    }
  }
  return out;
}

// Progress of a whole problem from one metric group's (`before` bones done, `share` in this group).
NearestProgress group_progress(const NearestProgress& progress, double before, double share, double bones) {
  return [=](double f) {
    if (progress) progress((before + f * share) / bones);
  };
}

}  // namespace

NearestBones nearest_bones_pruned_in_group(const DistanceProblem& p, const std::vector<uint32_t>& group, int k,
                                           int threads, const NearestProgress& progress) {
  return to_nearest(solve_group_rows(p, group, k, threads, progress));
}

NearestBones nearest_bones_pruned(const DistanceProblem& p, int k, int threads, const NearestProgress& progress) {
  if (!p.graph) fail(ErrorKind::Internal, "nearest bones: no graph");
  neighbor_offsets(p.neighbors);  // throws for a neighbourhood other than 6 or 26
  const std::vector<std::vector<uint32_t>> groups = bones_by_metric(p);
  if (groups.empty()) fail(ErrorKind::Internal, "nearest bones: no bones");
  std::vector<NearestBones> parts;
  size_t done = 0;
  for (const auto& group : groups) {
    parts.push_back(nearest_bones_pruned_in_group(
        p, group, k, threads, group_progress(progress, double(done), double(group.size()), double(p.bones()))));
    done += group.size();
  }
  if (parts.size() == 1) return std::move(parts[0]);
  return merge_nearest_groups(parts, p.graph->size(), k);
}

NearestBones nearest_bones_pruned_at(const DistanceProblem& p, int k, int threads, const std::vector<int32_t>& at,
                                     std::vector<int64_t>& reached, const NearestProgress& progress) {
  if (!p.graph) fail(ErrorKind::Internal, "nearest bones: no graph");
  neighbor_offsets(p.neighbors);
  for (int32_t v : at)
    if (v >= 0 && size_t(v) >= p.graph->size()) fail(ErrorKind::Internal, "nearest bones: voxel out of range");
  const std::vector<std::vector<uint32_t>> groups = bones_by_metric(p);
  if (groups.empty()) fail(ErrorKind::Internal, "nearest bones: no bones");
  reached.assign(p.bones(), 0);
  std::vector<NearestBones> parts;
  size_t done = 0;
  for (const auto& group : groups) {  // each group's rows are freed once read
    parts.push_back(
        rows_at(solve_group_rows(p, group, k, threads,
                                 group_progress(progress, double(done), double(group.size()), double(p.bones()))),
                at, reached));
    done += group.size();
  }
  if (parts.size() == 1) return std::move(parts[0]);
  return merge_nearest_groups(parts, at.size(), k);
}

}  // namespace aiw
