// TriMesh: a plain triangle mesh (positions and index triples), the input of every voxelization.
#pragma once
#include <cstdint>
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

// A key of the undirected edge (a, b): the same for (b, a).
inline uint64_t edge_key(uint32_t a, uint32_t b) { return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a; }

// Connected parts of the mesh's surface (vertices joined by triangles), one label per vertex: the smallest
// vertex index of its part.
std::vector<uint32_t> surface_parts(const TriMesh& mesh);

// Throws aiw::Error(Input) naming `what` when a position is NaN/inf or an index is out of range.
void check_mesh(const TriMesh& mesh, const std::string& what);

}  // namespace aiw
