// Measures of triangle meshes: enclosed volume, area, vertex normals, and edge topology (is it a closed,
// consistently oriented 2-manifold?).
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/mesh.hpp"

namespace aiw {

// Signed volume enclosed by the mesh (divergence theorem; positive for a closed outward-facing mesh).
double signed_volume(const TriMesh& mesh);
double surface_area(const TriMesh& mesh);

// Area-weighted vertex normals (unit length; zero for vertices of zero-area triangles only).
std::vector<glm::vec3> vertex_normals(const TriMesh& mesh);

// How the triangles meet along their edges. A closed, consistently oriented 2-manifold has only
// interior edges (each used by exactly two triangles, once in each direction).
struct EdgeTopology {
  size_t edges = 0;                 // distinct undirected edges
  size_t boundary_edges = 0;        // used by one triangle: a hole's rim
  size_t nonmanifold_edges = 0;     // used by three or more triangles
  size_t misoriented_edges = 0;     // used twice in the same direction (neighbours wound oppositely)
  size_t nonmanifold_vertices = 0;  // vertices whose triangles form more than one fan
  size_t components = 0;            // edge-connected groups of triangles
  size_t degenerate_triangles = 0;  // zero area (within 1e-12 of the squared bounding-box diagonal)
  bool closed_manifold() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 && nonmanifold_vertices == 0;
  }
};
EdgeTopology edge_topology(const TriMesh& mesh);

}  // namespace aiw
