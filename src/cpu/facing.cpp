#include "cpu/facing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cpu/lbs.hpp"

namespace aiw {

std::vector<glm::dvec3> outward_vertex_normals(const TriMesh& mesh) {
  double volume6 = 0;  // six times the signed volume
  for (const glm::uvec3& t : mesh.triangles)
    volume6 += glm::dot(glm::dvec3(mesh.positions[t[0]]),
                        glm::cross(glm::dvec3(mesh.positions[t[1]]), glm::dvec3(mesh.positions[t[2]])));
  const double sign = volume6 < 0 ? -1.0 : 1.0;
  std::vector<glm::dvec3> out;
  for (const glm::vec3& n : vertex_normals(mesh.positions, mesh.triangles)) out.push_back(sign * glm::dvec3(n));
  return out;
}

std::vector<double> facing_distances(const TriMesh& mesh, const std::vector<double>& distances, int bones,
                                     const std::vector<std::vector<glm::dvec3>>& bone_points, double facing) {
  const size_t nv = mesh.positions.size(), nb = size_t(bones);
  const std::vector<glm::dvec3> normal = outward_vertex_normals(mesh);
  std::vector<double> out(distances.size(), std::numeric_limits<double>::infinity());
  const double reach = (2.0 + facing) / facing;  // s ranges over [d * 2 / (2 + f), d * 2 / f]
  for (size_t v = 0; v < nv; ++v) {
    const double* row = &distances[v * nb];
    const double nearest = *std::min_element(row, row + nb);
    const glm::dvec3 p(mesh.positions[v]);
    for (size_t b = 0; b < nb; ++b) {
      if (!std::isfinite(row[b]) || row[b] > nearest * reach) continue;
      double best = std::numeric_limits<double>::infinity();
      glm::dvec3 from = p;
      for (const glm::dvec3& q : bone_points[b]) {
        const double d2 = glm::dot(p - q, p - q);
        if (d2 < best) best = d2, from = q;
      }
      const glm::dvec3 dir = p - from;
      const double cosine = glm::length(dir) > 0 ? glm::dot(glm::normalize(dir), normal[v]) : 1.0;
      out[v * nb + b] = row[b] * 2.0 / (cosine + 1.0 + facing);
    }
  }
  return out;
}

}  // namespace aiw
