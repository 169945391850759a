#include "core/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace aiw {

void TriMesh::append(const TriMesh& other) {
  const auto base = static_cast<unsigned>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  for (const auto& t : other.triangles) triangles.push_back(t + glm::uvec3(base));
}

glm::dvec3 TriMesh::bbox_min() const {
  glm::dvec3 m(std::numeric_limits<double>::infinity());
  for (const auto& p : positions) m = glm::min(m, glm::dvec3(p));
  return m;
}

glm::dvec3 TriMesh::bbox_max() const {
  glm::dvec3 m(-std::numeric_limits<double>::infinity());
  for (const auto& p : positions) m = glm::max(m, glm::dvec3(p));
  return m;
}

std::vector<uint32_t> surface_parts(const TriMesh& mesh) {
  std::vector<uint32_t> up(mesh.positions.size());
  for (uint32_t v = 0; v < up.size(); ++v) up[v] = v;
  auto root = [&](uint32_t v) {
    while (up[v] != v) v = up[v] = up[up[v]];
    return v;
  };
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) {
      const uint32_t a = root(t[0]), b = root(t[k]);
      up[std::max(a, b)] = std::min(a, b);
    }
  for (uint32_t v = 0; v < up.size(); ++v) up[v] = root(v);
  return up;
}

void check_mesh(const TriMesh& mesh, const std::string& what) {
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const auto& p = mesh.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail(ErrorKind::Input, what + ": vertex " + std::to_string(i) +
                                 " has a NaN or infinite position; fix or remove it in the modelling tool");
  }
  const auto n = mesh.positions.size();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri.x >= n || tri.y >= n || tri.z >= n)
      fail(ErrorKind::Input, what + ": triangle " + std::to_string(t) + " refers to a vertex index past the " +
                                 std::to_string(n) + " vertices; the file is corrupt");
  }
}

}  // namespace aiw
