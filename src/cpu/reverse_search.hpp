// What the K-nearest solve (--candidates K) leaves out of a vertex's row, found after the solve: a lower bound
// of a bone's distance to one voxel from the straight line (also the heat weights' bound,
// pipeline/heat_candidates.hpp), and the exact distances by a Dijkstra backwards from that voxel (Eq. 2's prune,
// pipeline/candidate_tail.hpp).
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <utility>
#include <vector>

#include "cpu/anatomic_distance.hpp"

namespace aiw {

// Fixed-point units a path must cost per voxel width of straight-line length: every step costs at least
// round(kDistanceUnits |step| (1 + beta)) >= (kDistanceUnits - 0.5) |step|, and the steps are at least as long
// as the line between the path's ends.
constexpr double kUnitsPerWidthAtLeast = double(kDistanceUnits) - 0.5;

// A bone's source voxels in chunks of consecutive compact indices (bricks: compact order is brick order), each
// with its bounding box, so that the nearest source to a point skips the chunks that cannot hold it.
struct SourceChunks {
  std::vector<glm::ivec3> coord;
  std::vector<std::pair<glm::ivec3, glm::ivec3>> box;  // per chunk: min, max
};

SourceChunks source_chunks(const TraversalGraph& g, std::vector<uint32_t> src);

// Squared straight-line distance (voxel widths) from c to the nearest source, or +inf without sources.
double nearest_source_sq(const SourceChunks& s, const glm::ivec3& c);

// A Dijkstra backwards from one voxel over one metric group's costs: R(x) is the cost of the cheapest path from x
// to the start, so a step from x back to its neighbour y costs entering x. Settled one level (kDistanceUnits) at a
// time; every step costs at least one level, so after `level` levels every voxel with R < level units is settled
// and final, and a bone's distance D_b is the least R of its source voxels settled in the first level that holds
// one (a level's voxels come in any order).
struct ReverseSearch {
  const DistanceProblem& p;
  const std::vector<std::array<uint32_t, 3>>& costs;
  std::vector<std::pair<uint32_t, uint32_t>> sources;  // (voxel, bone) of the group's bones, sorted
  std::vector<uint32_t> dist, touched, current;
  std::vector<uint8_t> done;  // per voxel: bit 0 settled, bit 1 a source of the group's bones
  std::vector<std::vector<uint32_t>> bucket;
  size_t queued = 0;
  uint64_t level = 0, settled = 0;

  // group: bones of one metric (cpu/nearest_bones.hpp, bones_by_metric)
  ReverseSearch(const DistanceProblem& problem, const std::vector<uint32_t>& group);
  void start(uint32_t voxel);  // a new search from `voxel`
  // Settles level `level` and moves to the next; found(bone, D) for each source voxel settled there.
  template <class Found>
  void advance(Found found);

 private:
  void offer(uint32_t w, uint64_t d);
};

template <class Found>
void ReverseSearch::advance(Found found) {
  const auto& offs = neighbor_offsets(p.neighbors);
  int32_t nbr[26];
  current.swap(bucket[level % bucket.size()]);
  queued -= current.size();
  for (uint32_t x : current) {
    if (done[x] & 1 || dist[x] / kDistanceUnits != level) continue;
    done[x] |= 1;
    ++settled;
    if (done[x] & 2) {  // a source voxel
      const auto range = std::equal_range(sources.begin(), sources.end(), std::make_pair(x, 0u),
                                          [](const auto& a, const auto& b) { return a.first < b.first; });
      for (auto it = range.first; it != range.second; ++it) found(it->second, dist[x]);
    }
    p.graph->neighbors(x, p.neighbors, nbr);
    for (size_t n = 0; n < offs.size(); ++n)
      if (nbr[n] >= 0 && !(done[nbr[n]] & 1))
        offer(uint32_t(nbr[n]), uint64_t(dist[x]) + costs[p.graph->muscle_class[x]][offs[n].kind]);
  }
  current.clear();
  ++level;
}

}  // namespace aiw
