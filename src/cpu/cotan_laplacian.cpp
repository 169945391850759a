#include "cpu/cotan_laplacian.hpp"

#include <cmath>
#include <map>
#include <unordered_map>

namespace aiw {

namespace {

// cot of the angle at a in triangle (a, b, c); 0 when the triangle is degenerate.
double cot_at(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 u = b - a, v = c - a;
  const double cross = glm::length(glm::cross(u, v));
  return cross > 1e-300 ? glm::dot(u, v) / cross : 0.0;
}

// Adds the triangle's share of the mixed Voronoi area to each corner: the Voronoi areas when no angle is obtuse,
// else half the area to the obtuse corner and a quarter to each other.
void add_areas(const glm::dvec3 p[3], const double cot[3], const uint32_t idx[3], std::vector<double>& area) {
  const double whole = 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
  for (int k = 0; k < 3; ++k)
    if (glm::dot(p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]) < 0) {
      for (int m = 0; m < 3; ++m) area[idx[m]] += m == k ? 0.5 * whole : 0.25 * whole;
      return;
    }
  for (int k = 0; k < 3; ++k) {
    // corner k's Voronoi area: (|e_k+1|^2 cot_k+2 ... ) / 8 over its two edges
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double len_b = glm::dot(p[b] - p[k], p[b] - p[k]);  // edge k-b, opposite corner a
    const double len_a = glm::dot(p[a] - p[k], p[a] - p[k]);  // edge k-a, opposite corner b
    area[idx[k]] += (len_b * cot[a] + len_a * cot[b]) / 8.0;
  }
}

}  // namespace

CotanLaplacian cotan_laplacian(const TriMesh& mesh) {
  const size_t nv = mesh.positions.size();
  std::unordered_map<uint64_t, int> faces_on_edge;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] != t[(k + 1) % 3]) ++faces_on_edge[edge_key(t[k], t[(k + 1) % 3])];
  CotanLaplacian out;
  out.area.assign(nv, 0.0);
  std::map<uint64_t, double> edge_weight;  // ordered: the triplets come out in a fixed order
  for (const glm::uvec3& t : mesh.triangles) {
    const uint32_t idx[3] = {t[0], t[1], t[2]};
    if (idx[0] == idx[1] || idx[1] == idx[2] || idx[0] == idx[2]) continue;
    const glm::dvec3 p[3] = {glm::dvec3(mesh.positions[idx[0]]), glm::dvec3(mesh.positions[idx[1]]),
                             glm::dvec3(mesh.positions[idx[2]])};
    const double cot[3] = {cot_at(p[0], p[1], p[2]), cot_at(p[1], p[2], p[0]), cot_at(p[2], p[0], p[1])};
    for (int k = 0; k < 3; ++k) {  // corner k is opposite edge (k+1, k+2)
      const uint64_t e = edge_key(idx[(k + 1) % 3], idx[(k + 2) % 3]);
      edge_weight[e] += cot[k] / faces_on_edge[e];
    }
    add_areas(p, cot, idx, out.area);
  }
  std::vector<double> diagonal(nv, 0.0);
  for (const auto& [e, w] : edge_weight) {
    const uint32_t a = uint32_t(e >> 32), b = uint32_t(e & 0xffffffffu);
    out.entries.push_back({a, b, -w});
    out.entries.push_back({b, a, -w});
    diagonal[a] += w;
    diagonal[b] += w;
  }
  for (size_t v = 0; v < nv; ++v) out.entries.push_back({uint32_t(v), uint32_t(v), diagonal[v]});
  return out;
}

}  // namespace aiw
