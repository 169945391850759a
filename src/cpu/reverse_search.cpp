// Lower bounds and backward searches for the bones a K-nearest row leaves out (reverse_search.hpp).
#include "cpu/reverse_search.hpp"

#include <algorithm>
#include <limits>

#include "core/error.hpp"

namespace aiw {

namespace {
constexpr size_t kChunk = 64;  // source voxels per bounding box of the nearest-source search
}

SourceChunks source_chunks(const TraversalGraph& g, std::vector<uint32_t> src) {
  std::sort(src.begin(), src.end());
  SourceChunks out;
  for (uint32_t s : src) out.coord.push_back(g.coord_of(s));
  for (size_t i = 0; i < out.coord.size(); i += kChunk) {
    glm::ivec3 lo = out.coord[i], hi = out.coord[i];
    for (size_t j = i; j < std::min(out.coord.size(), i + kChunk); ++j)
      lo = glm::min(lo, out.coord[j]), hi = glm::max(hi, out.coord[j]);
    out.box.emplace_back(lo, hi);
  }
  return out;
}

double nearest_source_sq(const SourceChunks& s, const glm::ivec3& c) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < s.box.size(); ++k) {
    const glm::dvec3 gap = glm::dvec3(glm::max(glm::ivec3(0), glm::max(s.box[k].first - c, c - s.box[k].second)));
    if (glm::dot(gap, gap) >= best) continue;
    for (size_t j = k * kChunk; j < std::min(s.coord.size(), (k + 1) * kChunk); ++j) {
      const glm::dvec3 d = glm::dvec3(s.coord[j] - c);
      best = std::min(best, glm::dot(d, d));
    }
  }
  return best;
}

ReverseSearch::ReverseSearch(const DistanceProblem& problem, const std::vector<uint32_t>& group)
    : p(problem), costs(problem.class_costs[group[0]]), dist(problem.graph->size(), kUnreached),
      done(problem.graph->size(), 0) {
  for (uint32_t b : group)
    for (uint32_t s : p.sources[b]) sources.emplace_back(s, b);
  std::sort(sources.begin(), sources.end());
  for (const auto& [voxel, bone] : sources) done[voxel] = 2;
  uint32_t max_cost = 0;
  for (const auto& x : costs) max_cost = std::max({max_cost, x[0], x[1], x[2]});
  bucket.resize(max_cost / kDistanceUnits + 2);
}

void ReverseSearch::offer(uint32_t w, uint64_t d) {
  if (d >= dist[w]) return;
  if (d >= kUnreached) fail(ErrorKind::Bind, "an anatomic distance overflowed the 32-bit fixed point");
  if (dist[w] == kUnreached) touched.push_back(w);
  dist[w] = uint32_t(d);
  bucket[(d / kDistanceUnits) % bucket.size()].push_back(w);
  ++queued;
}

void ReverseSearch::start(uint32_t voxel) {
  for (uint32_t x : touched) dist[x] = kUnreached, done[x] &= 2;
  for (auto& b : bucket) b.clear();
  touched.clear();
  queued = 0;
  level = 0;
  offer(voxel, 0);
}

}  // namespace aiw
