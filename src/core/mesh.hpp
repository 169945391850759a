// TriMesh: a plain triangle mesh (positions and index triples), the input of every voxelization.
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace aiw {

struct TriMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;  // indices into positions

  // Appends `other`, offsetting its indices.
  void append(const TriMesh& other);
  // Axis-aligned bounds of the positions; {+inf,-inf} when empty.
  glm::dvec3 bbox_min() const;
  glm::dvec3 bbox_max() const;
};

// Throws aiw::Error(Input) naming `what` when a position is NaN/inf or an index is out of range.
void check_mesh(const TriMesh& mesh, const std::string& what);

}  // namespace aiw
