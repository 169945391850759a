#include "pipeline/bone_visibility.hpp"

#include <algorithm>
#include <cmath>

namespace aiw {

namespace {

// True when a point of the segment a..b (sampled every quarter voxel, ends excluded) lies in a voxel that is not
// traversable: the segment leaves the body.
bool leaves_body(const TraversalGraph& graph, const glm::dvec3& a, const glm::dvec3& b) {
  const int steps = std::max(1, int(std::ceil(glm::length(b - a) / graph.spec.width * 4.0)));
  for (int k = 1; k < steps; ++k)
    if (graph.compact_at(graph.spec.voxel_of(a + (b - a) * (double(k) / steps))) < 0) return true;
  return false;
}

}  // namespace

BoneVisible bone_visibility(const TriMesh& mesh, const TraversalGraph& graph, const NearestSources& sources,
                            const SegmentOcclusion& occlusion) {
  return [&mesh, &graph, &sources, &occlusion](size_t v, uint32_t b) {
    const glm::dvec3 p(mesh.positions[v]), to = sources.lookup(v, b);
    switch (occlusion.crossing(uint32_t(v), to, graph.spec.width)) {
      case Crossing::None: return true;
      case Crossing::OtherPart: return false;
      case Crossing::OwnPart: return !leaves_body(graph, p, to);
    }
    return true;
  };
}

}  // namespace aiw
