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

NearestSources::NearestSources(const TriMesh& mesh, const std::vector<std::vector<glm::dvec3>>& points)
    : mesh_(mesh), points_(points), index_(mesh.positions.size() * points.size(), -1) {}

int32_t NearestSources::search(size_t v, uint32_t b) const {
  const glm::dvec3 p(mesh_.positions[v]);
  double best = std::numeric_limits<double>::infinity();
  int32_t out = -1;
  for (size_t k = 0; k < points_[b].size(); ++k)
    if (const double d2 = glm::dot(p - points_[b][k], p - points_[b][k]); d2 < best) best = d2, out = int32_t(k);
  return out;
}

glm::dvec3 NearestSources::find(size_t v, uint32_t b) {
  int32_t& k = index_[v * points_.size() + b];
  if (k < 0) k = search(v, b);
  return k < 0 ? glm::dvec3(mesh_.positions[v]) : points_[b][size_t(k)];
}

glm::dvec3 NearestSources::lookup(size_t v, uint32_t b) const {
  int32_t k = index_[v * points_.size() + b];
  if (k < 0) k = search(v, b);
  return k < 0 ? glm::dvec3(mesh_.positions[v]) : points_[b][size_t(k)];
}

double facing_cosine(const glm::dvec3& normal, const glm::dvec3& vertex, const glm::dvec3& source) {
  const glm::dvec3 dir = vertex - source;
  return glm::length(dir) > 0 ? glm::dot(glm::normalize(dir), normal) : 1.0;
}

std::vector<double> facing_distances(const TriMesh& mesh, const std::vector<double>& distances, NearestSources& sources,
                                     double facing) {
  const size_t nv = mesh.positions.size(), nb = sources.bones();
  const std::vector<glm::dvec3> normal = outward_vertex_normals(mesh);
  std::vector<double> out(distances.size(), std::numeric_limits<double>::infinity());
  const double reach = (2.0 + facing) / facing;  // s ranges over [d * 2 / (2 + f), d * 2 / f]
  for (size_t v = 0; v < nv; ++v) {
    const double* row = &distances[v * nb];
    const double nearest = *std::min_element(row, row + nb);
    for (size_t b = 0; b < nb; ++b) {
      if (!std::isfinite(row[b]) || row[b] > nearest * reach) continue;
      const double cosine = facing_cosine(normal[v], glm::dvec3(mesh.positions[v]), sources.find(v, uint32_t(b)));
      out[v * nb + b] = row[b] * 2.0 / (cosine + 1.0 + facing);
    }
  }
  return out;
}

}  // namespace aiw
