// Geometric queries on triangle meshes: nearest point (a bounding-volume hierarchy) and triangle
// pairs that intersect each other (self-intersections of a posed skin).
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/mesh.hpp"

namespace aiw {

// The point of triangle (a, b, c) nearest to p (Ericson, Real-Time Collision Detection, 5.1.5).
glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c);

// Nearest-point queries against a fixed set of triangles (copied in; positions in double).
class TriangleBvh {
 public:
  TriangleBvh() = default;
  explicit TriangleBvh(const TriMesh& mesh);
  // Only the triangles for which keep[i] is true.
  TriangleBvh(const TriMesh& mesh, const std::vector<bool>& keep);
  bool empty() const { return tris_.empty(); }
  size_t size() const { return tris_.size(); }

  struct Hit {
    double distance = INFINITY;
    glm::dvec3 point{0.0};
    int triangle = -1;  // index into the mesh's triangles
  };
  // The nearest point within max_distance (distance INFINITY and triangle -1 when there is none).
  Hit nearest(const glm::dvec3& p, double max_distance = INFINITY) const;

 private:
  struct Tri {
    glm::dvec3 a, b, c;
    int index;
  };
  struct Node {
    glm::dvec3 lo, hi;
    int left = -1, right = -1;  // children (internal node), or -1
    int first = 0, count = 0;   // triangle range (leaf)
  };
  void build(int node, int first, int count);
  std::vector<Tri> tris_;
  std::vector<Node> nodes_;
};

// Whether two triangles intersect (share a point), decided by testing each one's edges against the
// other (exact up to floating-point rounding for non-coplanar pairs; coplanar pairs count as not
// intersecting).
bool triangles_intersect(const glm::dvec3 t0[3], const glm::dvec3 t1[3]);

// The pairs (i < j) of triangles of `mesh` that intersect and share no vertex. Triangles with
// consider[i] == false take no part (empty vector: all take part). Uniform-grid broad phase.
std::vector<std::pair<uint32_t, uint32_t>> self_intersections(const TriMesh& mesh,
                                                              const std::vector<bool>& consider = {});

}  // namespace aiw
