// CPU reference for Eq. 1: Dijkstra over the traversable voxels in exact fixed point.
#include "cpu/anatomic_distance.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace aiw {

uint32_t step_cost(int step_kind, double beta) {
  static const double length[3] = {1.0, std::sqrt(2.0), std::sqrt(3.0)};
  if (!std::isfinite(beta) || beta < 0) fail(ErrorKind::Input, "a pass penalty beta must be a finite number >= 0");
  const double units = std::round(double(kDistanceUnits) * length[step_kind] * (1.0 + beta));
  if (units >= double(kUnreached) / 4)
    fail(ErrorKind::Input,
         "a pass penalty beta of " + std::to_string(beta) + " is too large for the fixed-point distance");
  return uint32_t(units);
}

std::vector<std::array<uint32_t, 3>> class_step_costs(const MuscleClasses& classes,
                                                      const std::vector<double>& beta_of_muscle) {
  std::vector<std::array<uint32_t, 3>> out;
  for (uint64_t mask : classes.masks) {
    double beta = 0;
    for (size_t m = 0; m < 64; ++m)
      if (mask & (uint64_t(1) << m)) {
        if (m >= beta_of_muscle.size()) fail(ErrorKind::Internal, "muscle index past the beta table");
        beta = std::max(beta, beta_of_muscle[m]);
      }
    out.push_back({step_cost(0, beta), step_cost(1, beta), step_cost(2, beta)});
  }
  return out;
}

// Dijkstra with a bucket queue (Dial's algorithm) whose buckets are as wide as the cheapest step
// (kDistanceUnits: a face step with beta = 0). A step from a voxel in bucket k lands in bucket k+1 or later,
// so every voxel in the lowest non-empty bucket is final and the bucket can be settled in any order: the
// result is exactly Dijkstra's, in O(1) per queue operation.
std::vector<uint32_t> anatomic_distance_dijkstra(const DistanceProblem& p, size_t bone, uint64_t within) {
  const TraversalGraph& g = *p.graph;
  if (bone >= p.class_costs.size() || bone >= p.sources.size())
    fail(ErrorKind::Internal, "anatomic distance: bone " + std::to_string(bone) + " of " +
                                  std::to_string(p.class_costs.size()) + " cost tables and " +
                                  std::to_string(p.sources.size()) + " source lists");
  const std::vector<std::array<uint32_t, 3>>& class_costs = p.class_costs[bone];
  const auto& offs = neighbor_offsets(p.neighbors);
  int32_t nbr[26];
  uint32_t max_cost = 0;
  for (const auto& c : class_costs)
    for (uint32_t x : c) {
      if (x < kDistanceUnits) fail(ErrorKind::Internal, "a step costs less than one voxel width");
      max_cost = std::max(max_cost, x);
    }
  const size_t nbuckets = max_cost / kDistanceUnits + 2;
  std::vector<std::vector<uint32_t>> bucket(nbuckets);
  std::vector<uint32_t> dist(g.size(), kUnreached);
  std::vector<uint8_t> settled(g.size(), 0);
  size_t queued = 0;
  for (uint32_t s : p.sources[bone]) {
    if (s >= g.size()) fail(ErrorKind::Internal, "source voxel index out of range");
    if (dist[s] != 0) dist[s] = 0, bucket[0].push_back(s), ++queued;
  }
  // Every voxel of bucket k is final (a step costs at least one bucket), so their order is free. On a
  // large grid, visiting them in compact (brick) order touches the brick map and the per-voxel arrays
  // far more locally than the order they were reached in (a wavefront spread over the whole grid).
  // Measured on the 2-core EPYC (benchmarks/RESULTS.md): CesiumMan at 1024 (174 M grid voxels) 44 ->
  // 35 s; within noise from 5 M to 75 M voxels; 10-20 % slower at 256 (3 M), where the arrays fit the
  // cache and the sort is pure cost. So by default only from 2^24 grid voxels (64 MiB of dense index) up.
  const bool sort_buckets = g.spec.count() >= p.sort_buckets_from_voxels;
  std::vector<uint32_t> current;
  for (uint64_t k = 0; queued > 0; ++k) {
    if (within != kEveryVoxel && k * kDistanceUnits > within) {  // every voxel at most `within` away is settled
      for (size_t u = 0; u < g.size(); ++u)
        if (!settled[u]) dist[u] = kUnreached;
      break;
    }
    current.swap(bucket[k % nbuckets]);
    queued -= current.size();
    if (sort_buckets) std::sort(current.begin(), current.end());
    for (uint32_t u : current) {
      if (settled[u] || dist[u] / kDistanceUnits != k) continue;  // stale entry
      settled[u] = 1;
      const uint32_t d = dist[u];
      g.neighbors(u, p.neighbors, nbr);
      for (size_t n = 0; n < offs.size(); ++n) {
        const int32_t v = nbr[n];
        if (v < 0 || settled[v]) continue;
        const uint64_t nd = uint64_t(d) + class_costs[g.muscle_class[v]][offs[n].kind];
        if (nd >= kUnreached)
          fail(ErrorKind::Bind, "an anatomic distance overflowed the 32-bit fixed point; lower the resolution or beta");
        if (nd < dist[v]) {
          dist[v] = uint32_t(nd);
          bucket[(nd / kDistanceUnits) % nbuckets].push_back(uint32_t(v));
          ++queued;
        }
      }
    }
    current.clear();
  }
  return dist;
}

}  // namespace aiw
