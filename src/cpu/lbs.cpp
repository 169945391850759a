#include "cpu/lbs.hpp"

namespace aiw {

namespace {
// Cofactor matrix of a 3x3: columns cross(a1,a2), cross(a2,a0), cross(a0,a1) (= det(A) * A^-T).
glm::dmat3 cofactor(const glm::dmat3& a) {
  return glm::dmat3(glm::cross(a[1], a[2]), glm::cross(a[2], a[0]), glm::cross(a[0], a[1]));
}
}  // namespace

std::vector<glm::vec3> skin_positions(const std::vector<glm::vec3>& rest,
                                      const std::vector<std::array<uint16_t, kMaxInfluences>>& joints,
                                      const std::vector<std::array<float, kMaxInfluences>>& weights,
                                      const std::vector<glm::dmat4>& skin_matrix) {
  std::vector<glm::vec3> out(rest.size());
  for (size_t v = 0; v < rest.size(); ++v) {
    glm::dvec4 p(0.0);
    const glm::dvec4 r(glm::dvec3(rest[v]), 1.0);
    for (int i = 0; i < kMaxInfluences; ++i)
      if (weights[v][i] != 0.0f) p += double(weights[v][i]) * (skin_matrix[joints[v][i]] * r);
    out[v] = glm::vec3(p);
  }
  return out;
}

SkinnedPositionsNormals skin_positions_normals(const std::vector<glm::vec3>& rest,
                                               const std::vector<glm::vec3>& rest_normals,
                                               const std::vector<std::array<uint16_t, kMaxInfluences>>& joints,
                                               const std::vector<std::array<float, kMaxInfluences>>& weights,
                                               const std::vector<glm::dmat4>& skin_matrix) {
  SkinnedPositionsNormals out;
  out.positions.resize(rest.size());
  const bool with_normals = !rest_normals.empty();
  if (with_normals) out.normals.resize(rest.size());
  for (size_t v = 0; v < rest.size(); ++v) {
    glm::dmat4 m(0.0);
    for (int i = 0; i < kMaxInfluences; ++i)
      if (weights[v][i] != 0.0f) m += double(weights[v][i]) * skin_matrix[joints[v][i]];
    out.positions[v] = glm::vec3(m * glm::dvec4(glm::dvec3(rest[v]), 1.0));
    if (with_normals) {
      const glm::dvec3 n = cofactor(glm::dmat3(m)) * glm::dvec3(rest_normals[v]);
      const double len = glm::length(n);
      out.normals[v] = len > 1e-30 ? glm::vec3(n / len) : glm::vec3(0.0f);
    }
  }
  return out;
}

std::vector<glm::vec3> vertex_normals(const std::vector<glm::vec3>& positions,
                                      const std::vector<glm::uvec3>& triangles) {
  std::vector<glm::dvec3> acc(positions.size(), glm::dvec3(0.0));
  for (const auto& t : triangles) {
    if (t.x >= positions.size() || t.y >= positions.size() || t.z >= positions.size()) continue;
    const glm::dvec3 a(positions[t.x]), b(positions[t.y]), c(positions[t.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);  // length = 2 * area
    acc[t.x] += n;
    acc[t.y] += n;
    acc[t.z] += n;
  }
  std::vector<glm::vec3> out(positions.size(), glm::vec3(0.0f));
  for (size_t i = 0; i < acc.size(); ++i) {
    const double len = glm::length(acc[i]);
    if (len > 0) out[i] = glm::vec3(acc[i] / len);
  }
  return out;
}

}  // namespace aiw
