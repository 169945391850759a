// Which bone a vertex takes as its nearest in the heat weights (cpu/heat_weights.hpp): the one it faces away
// from. Blender's bone heat divides a vertex's distance to a bone by (cos + 1) / 2, cos between the vertex's
// normal and the direction from the bone to the vertex, so that in a crease (an ankle, an armpit, under a jaw)
// the skin on each side goes to the bone behind it, not to the nearer bone across the crease. aiw uses the
// milder
//
//   s(v, b) = d(v, b) * 2 / (cos + 1 + facing),   facing > 0 (`--facing`, default 1; 0 turns it off)
//
// for the choice only (the heat's H keeps the distance through the body); measured on the dev set (README).
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "core/mesh.hpp"

namespace aiw {

// Area-weighted vertex normals, all flipped when the mesh's signed volume is negative (an inside-out export),
// so that they point out of the body; zero for a vertex on no triangle.
std::vector<glm::dvec3> outward_vertex_normals(const TriMesh& mesh);

// Per vertex and bone, the bone's source point (voxel centre, the mesh's units) nearest to the vertex: the facing
// rule's direction and the end of the heat weights' visibility test (pipeline/bone_visibility.hpp). A search over
// the bone's source points, done once per pair and kept, so that the hand-over's second choice
// (pipeline/chain_handover.hpp) and the visibility test reuse what the facing rule found. Refers to `mesh` and
// `points`, which must outlive it.
class NearestSources {
 public:
  NearestSources(const TriMesh& mesh, const std::vector<std::vector<glm::dvec3>>& points);
  // Found once and kept (one thread at a time). A bone without source points gives the vertex itself.
  glm::dvec3 find(size_t v, uint32_t b);
  // As kept, or searched now without keeping it (safe from several threads at once).
  glm::dvec3 lookup(size_t v, uint32_t b) const;
  size_t bones() const { return points_.size(); }

 private:
  const TriMesh& mesh_;
  const std::vector<std::vector<glm::dvec3>>& points_;
  std::vector<int32_t> index_;  // per (vertex, bone): into points_[bone]; -1 not searched yet
  int32_t search(size_t v, uint32_t b) const;
};

// The cosine of the facing rule: between the vertex's outward normal and the direction from the bone's nearest
// source point to the vertex (1 where they coincide).
double facing_cosine(const glm::dvec3& normal, const glm::dvec3& vertex, const glm::dvec3& source);

// The selection distances s (row-major vertices x bones, as `distances`, +inf where the bone cannot be the
// vertex's nearest: unreached, or farther than (2 + facing) / facing times the vertex's nearest distance, which
// no cosine can make up for); the direction is taken from each bone's nearest source point.
std::vector<double> facing_distances(const TriMesh& mesh, const std::vector<double>& distances, NearestSources& sources,
                                     double facing);

}  // namespace aiw
