// Whether the straight segment from a mesh vertex to a point crosses the mesh's surface: the visibility test of
// Blender's bone heat ("can the vertex see the bone?", Baran & Popovic 2007), used by the heat weights
// (pipeline/bone_visibility.hpp). The triangles are bucketed in a uniform grid of about two triangles per cell;
// a segment walks the cells it passes (Amanatides & Woo) and tests their triangles (Moller & Trumbore).
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/mesh.hpp"

namespace aiw {

// What a segment from a vertex crosses: nothing, only triangles of the vertex's own connected part of the surface
// (core/mesh.hpp surface_parts), or a triangle of another part (an outfit over the body, an eye in the head).
enum class Crossing { None, OwnPart, OtherPart };

class SegmentOcclusion {
 public:
  explicit SegmentOcclusion(const TriMesh& mesh);  // keeps a reference to `mesh`

  // The triangles crossed by the segment from vertex `vertex` to `to`, leaving out the triangles that have the
  // vertex as a corner and crossings within `end_slack` (mesh units) of `to` (so that a segment may end a little
  // outside the surface, at a voxel centre of a thin part). OtherPart wins over OwnPart.
  Crossing crossing(uint32_t vertex, const glm::dvec3& to, double end_slack) const;

 private:
  const TriMesh& mesh_;
  std::vector<uint32_t> part_;  // per vertex
  glm::dvec3 lo_{0.0}, cell_{1.0};
  glm::ivec3 dims_{1};
  std::vector<uint32_t> start_;  // per cell: its first index into items_ (CSR); start_[cells] = items_.size()
  std::vector<uint32_t> items_;  // triangle indices

  size_t cell_index(const glm::ivec3& c) const {
    return (size_t(c.z) * size_t(dims_.y) + size_t(c.y)) * size_t(dims_.x) + size_t(c.x);
  }
  glm::ivec3 cell_of(const glm::dvec3& p) const;
  bool crosses(uint32_t triangle, uint32_t vertex, const glm::dvec3& from, const glm::dvec3& to,
               double end_slack) const;
};

}  // namespace aiw
