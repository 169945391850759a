// CPU reference of the K nearest bones per voxel: a multi-label Dijkstra (nearest_bones.hpp).
#include "cpu/nearest_bones.hpp"

#include <algorithm>
#include <map>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace aiw {
namespace {

struct Label {
  uint32_t d;
  uint32_t v;
  uint32_t b;
};

// Within a bucket: by voxel (compact order, for locality), then (distance, bone), the order each voxel
// must settle its labels in. Voxels of one bucket do not interact: a label settled in bucket k offers
// its neighbours only labels of later buckets, which can neither replace nor push out a label of bucket k.
bool label_before(const Label& x, const Label& y) {
  if (x.v != y.v) return x.v < y.v;
  if (x.d != y.d) return x.d < y.d;
  return x.b < y.b;
}

}  // namespace

void check_metric_group(const DistanceProblem& p, const std::vector<uint32_t>& group, int k) {
  if (k < 1) fail(ErrorKind::Internal, "nearest bones: K must be at least 1");
  if (group.empty()) fail(ErrorKind::Internal, "nearest bones: an empty group of bones");
  for (uint32_t b : group) {
    if (b >= p.class_costs.size() || b >= p.sources.size() || b >= kNoBone)
      fail(ErrorKind::Internal, "nearest bones: bone " + std::to_string(b) + " is not a bone of the problem");
    if (p.class_costs[b] != p.class_costs[group[0]])
      fail(ErrorKind::Internal, "nearest bones: the bones of one group must share their step costs (one metric)");
  }
  for (const auto& c : p.class_costs[group[0]])
    for (uint32_t x : c)
      if (x < kDistanceUnits) fail(ErrorKind::Internal, "a step costs less than one voxel width");
}

namespace {

// One voxel's K slots: first `settled` final labels in (distance, bone) order, then tentative labels (a
// real path's length, not yet final) in any order, then empty slots (kNoBone).
struct Slot {
  uint32_t d = kUnreached;
  uint32_t b = kNoBone;
};
struct Row {
  Slot* s;  // K slots of one voxel, contiguous (one cache line for K = 8)
  int k, settled;
};

// Offers label (nd, bone) to a voxel: kept, and true returned, unless the voxel already settled that bone,
// holds it at nd or less, or holds K labels ahead of it (then it cannot be one of the voxel's K nearest:
// nearest_bones.hpp). A kept label replaces the bone's longer tentative one, else an empty slot, else the
// worst tentative label.
bool offer(Row r, uint32_t nd, uint32_t bone) {
  auto after = [&](int x, int y) { return r.s[x].d > r.s[y].d || (r.s[x].d == r.s[y].d && r.s[x].b > r.s[y].b); };
  int empty = -1, worst = -1;
  for (int i = 0; i < r.k; ++i) {
    if (r.s[i].b == bone) {
      if (i < r.settled || r.s[i].d <= nd) return false;
      r.s[i].d = nd;
      return true;
    }
    if (r.s[i].b == kNoBone) {
      if (empty < 0) empty = i;
    } else if (i >= r.settled && (worst < 0 || after(i, worst))) {
      worst = i;
    }
  }
  const int slot = empty >= 0 ? empty : worst;
  if (slot < 0) return false;  // K settled labels
  if (empty < 0 && (nd > r.s[worst].d || (nd == r.s[worst].d && bone > r.s[worst].b))) return false;
  r.s[slot] = {nd, bone};
  return true;
}

// Settles label (d, bone) if it is still the voxel's tentative label of that bone (else it is stale).
bool settle(Row r, uint32_t d, uint32_t bone, uint8_t& settled) {
  for (int i = settled; i < r.k; ++i)
    if (r.s[i].b == bone && r.s[i].d == d) {
      std::swap(r.s[i], r.s[settled]);
      ++settled;
      return true;
    }
  return false;
}

}  // namespace

std::vector<std::vector<uint32_t>> bones_by_metric(const DistanceProblem& p) {
  std::vector<std::vector<uint32_t>> groups;
  for (uint32_t b = 0; b < p.class_costs.size(); ++b) {
    auto same = [&](const std::vector<uint32_t>& g) { return p.class_costs[g[0]] == p.class_costs[b]; };
    const auto it = std::find_if(groups.begin(), groups.end(), same);
    if (it == groups.end())
      groups.push_back({b});
    else
      it->push_back(b);
  }
  return groups;
}

// Dial's bucket queue as in anatomic_distance_dijkstra, over labels (distance, voxel, bone): buckets are
// one voxel width (the cheapest step) wide, so labels pushed while a bucket is settled land in later
// buckets, and sorting a bucket by (voxel, distance, bone) settles each voxel's labels in exact
// lexicographic order. As in
// Dijkstra, a label is queued only when it improves what its voxel holds (offer), so the queue holds
// about as many labels as the voxels keep.
NearestBones nearest_bones_in_group(const DistanceProblem& p, const std::vector<uint32_t>& group, int k) {
  check_metric_group(p, group, k);
  const TraversalGraph& g = *p.graph;
  const std::vector<std::array<uint32_t, 3>>& costs = p.class_costs[group[0]];
  const auto& offs = neighbor_offsets(p.neighbors);
  uint32_t max_cost = 0;
  for (const auto& c : costs) max_cost = std::max({max_cost, c[0], c[1], c[2]});
  const size_t nbuckets = max_cost / kDistanceUnits + 2;
  std::vector<std::vector<Label>> bucket(nbuckets);
  std::vector<Slot> slots(g.size() * size_t(k));
  std::vector<uint8_t> settled(g.size(), 0);
  // Per voxel, bit (bone % 64) of every bone it settled: with fewer than 65 bones an exact test that
  // refuses the commonest offer (a neighbour behind the bone's wavefront) without reading the row.
  std::vector<uint64_t> settled_bits(g.size(), 0);
  const bool bits_exact = *std::max_element(group.begin(), group.end()) < 64;
  auto row = [&](uint32_t v) { return Row{&slots[size_t(v) * size_t(k)], k, settled[v]}; };
  size_t queued = 0;
  for (uint32_t b : group)
    for (uint32_t s : p.sources[b]) {
      if (s >= g.size()) fail(ErrorKind::Internal, "source voxel index out of range");
      if (offer(row(s), 0, b)) bucket[0].push_back({0, s, b}), ++queued;
    }
  int32_t nbr[26];
  std::vector<Label> current;
  for (uint64_t level = 0; queued > 0; ++level) {
    current.swap(bucket[level % nbuckets]);
    queued -= current.size();
    std::sort(current.begin(), current.end(), label_before);
    for (const Label& l : current) {
      if (!settle(row(l.v), l.d, l.b, settled[l.v])) continue;  // stale: improved or pushed out since
      const uint64_t bit = uint64_t(1) << (l.b % 64);
      settled_bits[l.v] |= bit;
      g.neighbors(l.v, p.neighbors, nbr);
      for (size_t n = 0; n < offs.size(); ++n) {
        const int32_t w = nbr[n];
        if (w < 0 || settled[w] == k || (bits_exact && (settled_bits[w] & bit))) continue;
        const uint64_t nd = uint64_t(l.d) + costs[g.muscle_class[w]][offs[n].kind];
        if (nd >= kUnreached)
          fail(ErrorKind::Bind, "an anatomic distance overflowed the 32-bit fixed point; lower the resolution or beta");
        if (!offer(row(uint32_t(w)), uint32_t(nd), l.b)) continue;
        bucket[(nd / kDistanceUnits) % nbuckets].push_back({uint32_t(nd), uint32_t(w), l.b});
        ++queued;
      }
    }
    current.clear();
  }
  NearestBones out;
  out.k = k;
  out.distance.resize(slots.size());
  out.bone.resize(slots.size());
  for (size_t i = 0; i < slots.size(); ++i) out.distance[i] = slots[i].d, out.bone[i] = uint16_t(slots[i].b);
  return out;
}

// Per voxel, the K smallest (distance, bone) pairs of the groups' lists (each sorted that way).
NearestBones merge_nearest_groups(const std::vector<NearestBones>& parts, size_t voxels, int k) {
  NearestBones out;
  out.k = k;
  out.distance.assign(voxels * size_t(k), kUnreached);
  out.bone.assign(voxels * size_t(k), kNoBone);
  std::vector<std::pair<uint32_t, uint16_t>> all;
  for (size_t v = 0; v < voxels; ++v) {
    all.clear();
    for (const NearestBones& part : parts)
      for (int s = 0; s < k; ++s) {
        const size_t i = v * size_t(k) + size_t(s);
        if (part.bone[i] != kNoBone) all.emplace_back(part.distance[i], part.bone[i]);
      }
    std::sort(all.begin(), all.end());
    for (size_t s = 0; s < all.size() && s < size_t(k); ++s) {
      out.distance[v * size_t(k) + s] = all[s].first;
      out.bone[v * size_t(k) + s] = all[s].second;
    }
  }
  return out;
}

NearestBones nearest_bones(const DistanceProblem& p, int k, int threads) {
  if (!p.graph) fail(ErrorKind::Internal, "nearest bones: no graph");
  neighbor_offsets(p.neighbors);  // throws for a neighbourhood other than 6 or 26
  const std::vector<std::vector<uint32_t>> groups = bones_by_metric(p);
  if (groups.empty()) fail(ErrorKind::Internal, "nearest bones: no bones");
  std::vector<NearestBones> parts(groups.size());
  parallel_for(groups.size(), std::max(1, threads),
               [&](size_t i) { parts[i] = nearest_bones_in_group(p, groups[i], k); });
  if (parts.size() == 1) return std::move(parts[0]);
  return merge_nearest_groups(parts, p.graph->size(), k);
}

}  // namespace aiw
