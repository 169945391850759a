// The K-nearest solves' bone order (pruning_order.hpp).
#include "cpu/pruning_order.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace aiw {
namespace {

constexpr size_t kSampleVoxels = 4096;   // voxels the order is estimated on, for up to kFullSampleBones bones
constexpr size_t kFullSampleBones = 64;  // beyond, fewer samples: the greedy's work (bones^2 x samples) stays
                                         // linear in the bone count (a 500-bone rig: 524 samples)
constexpr size_t kSourcePoints = 16;     // source voxels per bone the straight-line distance is taken to

// Per bone of `group`, at most kSourcePoints of its source voxels' coordinates, spread over its list.
std::vector<std::vector<glm::vec3>> source_points(const DistanceProblem& p, const std::vector<uint32_t>& group) {
  std::vector<std::vector<glm::vec3>> out(group.size());
  for (size_t i = 0; i < group.size(); ++i) {
    const std::vector<uint32_t>& src = p.sources[group[i]];
    const size_t step = std::max<size_t>(1, (src.size() + kSourcePoints - 1) / kSourcePoints);
    for (size_t t = 0; t < src.size(); t += step) out[i].push_back(glm::vec3(p.graph->coord_of(src[t])));
  }
  return out;
}

// [bone][sample]: straight-line distance (voxels) from each of about kSampleVoxels voxels (fewer for many bones),
// evenly strided over the compact numbering (brick by brick, so spread over the body), to the nearest of the bone's
// source points (unused for a bone without sources).
std::vector<std::vector<float>> sample_distances(const TraversalGraph& g,
                                                 const std::vector<std::vector<glm::vec3>>& points) {
  const size_t wanted =
      std::max<size_t>(256, kSampleVoxels * kFullSampleBones / std::max(points.size(), kFullSampleBones));
  const size_t step = std::max<size_t>(1, g.size() / wanted);
  std::vector<glm::vec3> samples;
  for (size_t v = 0; v < g.size(); v += step) samples.push_back(glm::vec3(g.coord_of(uint32_t(v))));
  std::vector<std::vector<float>> out(points.size(), std::vector<float>(samples.size(), 0.0f));
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t s = 0; s < samples.size(); ++s) {
      float m = INFINITY;
      for (const glm::vec3& q : points[i]) {
        const glm::vec3 e = q - samples[s];
        m = std::min(m, glm::dot(e, e));
      }
      out[i][s] = std::sqrt(m);
    }
  return out;
}

// Per position of `group`, its rank by the distance of the bone's source centre from the mean of those
// centres (ties by position): the greedy order's tie-break.
std::vector<size_t> middle_rank(const std::vector<std::vector<glm::vec3>>& points) {
  std::vector<glm::dvec3> centre(points.size(), glm::dvec3(0));
  glm::dvec3 mid(0);
  size_t with = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].empty()) continue;
    for (const glm::vec3& q : points[i]) centre[i] += glm::dvec3(q) / double(points[i].size());
    mid += centre[i];
    ++with;
  }
  mid /= double(std::max<size_t>(with, 1));
  std::vector<std::pair<double, size_t>> by_gap;
  for (size_t i = 0; i < points.size(); ++i) by_gap.emplace_back(glm::length(centre[i] - mid), i);
  std::sort(by_gap.begin(), by_gap.end());
  std::vector<size_t> rank(points.size());
  for (size_t r = 0; r < by_gap.size(); ++r) rank[by_gap[r].second] = r;
  return rank;
}

// What adding a bone at distances `d` gains, compared in this order: how much it lowers the sum of the
// samples' K-th nearest chosen distances (`nearest`: per sample its K nearest, ascending), then how much it
// lowers the sum of all K of them (the only gain while fewer than K bones are chosen: a missing one is the cap).
std::pair<double, double> gain_of(const std::vector<float>& d, const std::vector<float>& nearest, size_t k) {
  double kth_gain = 0, sum_gain = 0;
  for (size_t s = 0; s < d.size(); ++s) {
    const float kth = nearest[s * k + k - 1], before = k >= 2 ? nearest[s * k + k - 2] : 0.0f;
    if (d[s] >= kth) continue;
    kth_gain += kth - std::max(d[s], before);  // the new K-th is the larger of d and the old (K-1)-th
    sum_gain += kth - d[s];
  }
  return {kth_gain, sum_gain};
}

}  // namespace

std::vector<uint32_t> pruning_order(const DistanceProblem& p, const std::vector<uint32_t>& group, int k) {
  const size_t kk = size_t(std::max(1, k)), n = group.size();
  const std::vector<std::vector<glm::vec3>> points = source_points(p, group);
  const std::vector<std::vector<float>> dist = sample_distances(*p.graph, points);
  const std::vector<size_t> rank = middle_rank(points);
  const size_t samples = n ? dist[0].size() : 0;
  const float cap = glm::length(glm::vec3(p.graph->spec.dims));  // no straight-line distance in the grid is longer
  std::vector<float> nearest(samples * kk, cap);                 // per sample its K nearest chosen distances, ascending
  std::vector<char> used(n, 0);
  for (size_t i = 0; i < n; ++i) used[i] = points[i].empty();  // they reach nothing: solved last
  std::vector<uint32_t> order;
  for (;;) {
    size_t pick = n;
    std::pair<double, double> pick_gain;
    for (size_t i = 0; i < n; ++i) {
      if (used[i]) continue;
      const std::pair<double, double> gain = gain_of(dist[i], nearest, kk);
      if (pick == n || gain > pick_gain || (gain == pick_gain && rank[i] < rank[pick])) pick = i, pick_gain = gain;
    }
    if (pick == n) break;
    used[pick] = 1;
    order.push_back(group[pick]);
    for (size_t s = 0; s < samples; ++s) {
      const float d = dist[pick][s];
      float* row = &nearest[s * kk];
      if (d >= row[kk - 1]) continue;
      size_t j = kk - 1;
      for (; j > 0 && row[j - 1] > d; --j) row[j] = row[j - 1];
      row[j] = d;
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (points[i].empty()) order.push_back(group[i]);
  return order;
}

}  // namespace aiw
