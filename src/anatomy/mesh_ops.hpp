// Triangle-mesh utilities for building anatomy examples and skins: welding, clipping, transforms,
// volume and area, normals, edge topology (is it a closed 2-manifold?), Taubin smoothing, a 3D
// convex hull, and OBJ output.
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/mesh.hpp"

namespace aiw {

// Merges vertices closer than `tolerance` (grid hashing, first vertex wins), then drops triangles
// whose indices are no longer distinct and exact duplicates of a kept triangle (same three vertices,
// any rotation of the same winding), and vertices no triangle uses.
TriMesh weld_vertices(const TriMesh& mesh, double tolerance);

// Drops vertices that no triangle uses (renumbering the triangles).
TriMesh compact_vertices(const TriMesh& mesh);

// Keeps the triangles whose centroid c satisfies lo <= c[axis] <= hi (axis 0, 1, 2 = x, y, z) and
// drops vertices no kept triangle uses. The same rule as an anatomy manifest's "keep".
TriMesh clip_by_centroid(const TriMesh& mesh, int axis, double lo, double hi);

// Every position mapped by the affine matrix m; the winding is reversed when m mirrors (det < 0),
// so outward-facing triangles stay outward-facing.
TriMesh transformed(const TriMesh& mesh, const glm::dmat4& m);

// Signed volume enclosed by the mesh (divergence theorem; positive for a closed outward-facing mesh).
double signed_volume(const TriMesh& mesh);
double surface_area(const TriMesh& mesh);

// Area-weighted vertex normals (unit length; zero for vertices of zero-area triangles only).
std::vector<glm::vec3> vertex_normals(const TriMesh& mesh);

// How the triangles meet along their edges. A closed, consistently oriented 2-manifold has only
// interior edges (each used by exactly two triangles, once in each direction).
struct EdgeTopology {
  size_t edges = 0;                // distinct undirected edges
  size_t boundary_edges = 0;       // used by one triangle: a hole's rim
  size_t nonmanifold_edges = 0;    // used by three or more triangles
  size_t misoriented_edges = 0;    // used twice in the same direction (neighbours wound oppositely)
  size_t nonmanifold_vertices = 0; // vertices whose triangles form more than one fan
  size_t components = 0;           // edge-connected groups of triangles
  size_t degenerate_triangles = 0; // zero area (within 1e-12 of the squared bounding-box diagonal)
  bool closed_manifold() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 && nonmanifold_vertices == 0;
  }
};
EdgeTopology edge_topology(const TriMesh& mesh);

// Taubin's λ|μ smoothing (1995) with the uniform (umbrella) Laplacian: `iterations` pairs of a
// shrinking step λ > 0 and an inflating step μ < −λ, which smooths without the shrinkage of plain
// Laplacian smoothing. Vertices on a boundary edge stay put.
void taubin_smooth(TriMesh& mesh, int iterations, double lambda = 0.5, double mu = -0.53);

// The convex hull of `points` as a closed, outward-facing triangle mesh (incremental algorithm in
// double precision; points within a small tolerance of the hull are dropped). Throws
// aiw::Error(Input) when the points do not span three dimensions.
TriMesh convex_hull(const std::vector<glm::dvec3>& points);

// The convex hull of `points` clipped to the half-space dot(n, p) <= d (n need not be unit length).
TriMesh clipped_convex_hull(const std::vector<glm::dvec3>& points, const glm::dvec3& n, double d);

// Writes `mesh` as a Wavefront OBJ (v and f lines, 1-based), positions with `decimals` digits after
// the point, each line of `header` as a "# " comment at the top. Atomic; throws Error(Output).
void save_obj(const TriMesh& mesh, const std::string& path, const std::string& header = "", int decimals = 6);

}  // namespace aiw
