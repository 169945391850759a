#include "cpu/segment_occlusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aiw {

SegmentOcclusion::SegmentOcclusion(const TriMesh& mesh) : mesh_(mesh), part_(surface_parts(mesh)) {
  if (mesh.triangles.empty()) return;
  const glm::dvec3 lo = mesh.bbox_min(), hi = mesh.bbox_max();
  // a flat or thin mesh is given some depth, so that its cells stay about as many as wanted
  const double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-30});
  const glm::dvec3 extent = glm::max(hi - lo, glm::dvec3(longest / 64.0));
  const double cells_wanted = std::max(1.0, double(mesh.triangles.size()) / 2.0);
  const double side = std::cbrt(extent.x * extent.y * extent.z / cells_wanted);
  for (int a = 0; a < 3; ++a) dims_[a] = std::clamp(int(std::ceil(extent[a] / side)), 1, 512);
  lo_ = lo;
  cell_ = extent / glm::dvec3(dims_);
  const size_t cells = size_t(dims_.x) * size_t(dims_.y) * size_t(dims_.z);
  auto each_cell = [&](const glm::uvec3& t, auto&& f) {  // the cells of the triangle's bounding box
    glm::dvec3 a(mesh.positions[t[0]]), b = a;
    for (int k = 1; k < 3; ++k) {
      a = glm::min(a, glm::dvec3(mesh.positions[t[k]]));
      b = glm::max(b, glm::dvec3(mesh.positions[t[k]]));
    }
    const glm::ivec3 c0 = cell_of(a), c1 = cell_of(b);
    for (int z = c0.z; z <= c1.z; ++z)
      for (int y = c0.y; y <= c1.y; ++y)
        for (int x = c0.x; x <= c1.x; ++x) f(cell_index({x, y, z}));
  };
  std::vector<uint32_t> next(cells + 1, 0);
  for (const glm::uvec3& t : mesh.triangles) each_cell(t, [&](size_t c) { ++next[c + 1]; });
  for (size_t c = 0; c < cells; ++c) next[c + 1] += next[c];
  start_ = next;
  items_.resize(next[cells]);
  for (uint32_t i = 0; i < mesh.triangles.size(); ++i)
    each_cell(mesh.triangles[i], [&](size_t c) { items_[next[c]++] = i; });
}

glm::ivec3 SegmentOcclusion::cell_of(const glm::dvec3& p) const {
  glm::ivec3 c;
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(int(std::floor((p[a] - lo_[a]) / cell_[a])), 0, dims_[a] - 1);
  return c;
}

// Moller & Trumbore: the segment from..to meets the triangle at a parameter in (0, 1], away from `to`.
bool SegmentOcclusion::crosses(uint32_t triangle, uint32_t vertex, const glm::dvec3& from, const glm::dvec3& to,
                               double end_slack) const {
  const glm::uvec3& t = mesh_.triangles[triangle];
  if (t[0] == vertex || t[1] == vertex || t[2] == vertex) return false;
  const glm::dvec3 p0(mesh_.positions[t[0]]);
  const glm::dvec3 e1 = glm::dvec3(mesh_.positions[t[1]]) - p0, e2 = glm::dvec3(mesh_.positions[t[2]]) - p0;
  const glm::dvec3 dir = to - from, pv = glm::cross(dir, e2);
  const double det = glm::dot(e1, pv);
  if (std::abs(det) < 1e-300) return false;  // parallel to the triangle's plane
  const glm::dvec3 tv = from - p0, qv = glm::cross(tv, e1);
  const double u = glm::dot(tv, pv) / det, w = glm::dot(dir, qv) / det, s = glm::dot(e2, qv) / det;
  if (u < 0.0 || w < 0.0 || u + w > 1.0 || s <= 1e-6 || s > 1.0) return false;
  return glm::length(to - (from + s * dir)) > end_slack;
}

Crossing SegmentOcclusion::crossing(uint32_t vertex, const glm::dvec3& to, double end_slack) const {
  if (items_.empty()) return Crossing::None;
  const glm::dvec3 from(mesh_.positions[vertex]), dir = to - from;
  glm::ivec3 c = cell_of(from), step;
  const glm::ivec3 last = cell_of(to);
  glm::dvec3 t_max, t_delta;  // per axis: the segment parameter at the next cell wall, and between two walls
  for (int a = 0; a < 3; ++a) {
    step[a] = dir[a] > 0 ? 1 : (dir[a] < 0 ? -1 : 0);
    t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    if (step[a] == 0) continue;
    t_max[a] = (lo_[a] + (c[a] + (step[a] > 0 ? 1 : 0)) * cell_[a] - from[a]) / dir[a];
    t_delta[a] = cell_[a] / std::abs(dir[a]);
  }
  Crossing out = Crossing::None;
  for (int guard = dims_.x + dims_.y + dims_.z + 3; guard > 0; --guard) {
    const size_t k = cell_index(c);
    for (uint32_t i = start_[k]; i < start_[k + 1]; ++i) {
      if (!crosses(items_[i], vertex, from, to, end_slack)) continue;
      if (part_[mesh_.triangles[items_[i]][0]] != part_[vertex]) return Crossing::OtherPart;
      out = Crossing::OwnPart;
    }
    if (c == last) break;
    const int a = t_max.x < t_max.y ? (t_max.x < t_max.z ? 0 : 2) : (t_max.y < t_max.z ? 1 : 2);
    if (t_max[a] > 1.0) break;
    c[a] += step[a];
    if (c[a] < 0 || c[a] >= dims_[a]) break;  // `to` lies outside the mesh's box
    t_max[a] += t_delta[a];
  }
  return out;
}

}  // namespace aiw
