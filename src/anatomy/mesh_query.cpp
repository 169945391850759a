#include "anatomy/mesh_query.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace aiw {

glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

TriangleBvh::TriangleBvh(const TriMesh& mesh) : TriangleBvh(mesh, std::vector<bool>(mesh.triangles.size(), true)) {}

TriangleBvh::TriangleBvh(const TriMesh& mesh, const std::vector<bool>& keep) {
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!keep[i]) continue;
    const glm::uvec3& t = mesh.triangles[i];
    tris_.push_back(
        {glm::dvec3(mesh.positions[t.x]), glm::dvec3(mesh.positions[t.y]), glm::dvec3(mesh.positions[t.z]), int(i)});
  }
  if (tris_.empty()) return;
  nodes_.reserve(2 * tris_.size() / 4 + 2);
  nodes_.push_back({});
  build(0, 0, int(tris_.size()));
}

void TriangleBvh::build(int node, int first, int count) {
  glm::dvec3 lo(INFINITY), hi(-INFINITY), clo(INFINITY), chi(-INFINITY);
  for (int i = first; i < first + count; ++i) {
    const Tri& t = tris_[size_t(i)];
    lo = glm::min(lo, glm::min(t.a, glm::min(t.b, t.c)));
    hi = glm::max(hi, glm::max(t.a, glm::max(t.b, t.c)));
    const glm::dvec3 c = (t.a + t.b + t.c) / 3.0;
    clo = glm::min(clo, c), chi = glm::max(chi, c);
  }
  nodes_[size_t(node)].lo = lo, nodes_[size_t(node)].hi = hi;
  if (count <= 4) {
    nodes_[size_t(node)].first = first, nodes_[size_t(node)].count = count;
    return;
  }
  const glm::dvec3 ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
  const int mid = first + count / 2;
  std::nth_element(tris_.begin() + first, tris_.begin() + mid, tris_.begin() + first + count,
                   [axis](const Tri& p, const Tri& q) {
                     return (p.a[axis] + p.b[axis] + p.c[axis]) < (q.a[axis] + q.b[axis] + q.c[axis]);
                   });
  const int left = int(nodes_.size());
  nodes_.push_back({});
  nodes_.push_back({});
  nodes_[size_t(node)].left = left, nodes_[size_t(node)].right = left + 1;
  build(left, first, mid - first);
  build(left + 1, mid, first + count - mid);
}

TriangleBvh::Hit TriangleBvh::nearest(const glm::dvec3& p, double max_distance) const {
  Hit best;
  if (tris_.empty()) return best;
  double best2 = max_distance * max_distance;
  auto box2 = [&](const Node& n) {
    const glm::dvec3 d = glm::max(glm::max(n.lo - p, p - n.hi), glm::dvec3(0.0));
    return glm::dot(d, d);
  };
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[size_t(stack[--top])];
    if (box2(n) > best2) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const Tri& t = tris_[size_t(i)];
        const glm::dvec3 q = closest_point_on_triangle(p, t.a, t.b, t.c);
        const double d2 = glm::dot(q - p, q - p);
        if (d2 <= best2) best2 = d2, best.point = q, best.triangle = t.index, best.distance = std::sqrt(d2);
      }
      continue;
    }
    const Node& l = nodes_[size_t(n.left)];
    const Node& r = nodes_[size_t(n.right)];
    const bool left_first = box2(l) < box2(r);
    if (top + 2 > 128) continue;  // cannot happen for a median-split tree of < 2^60 triangles
    stack[top++] = left_first ? n.right : n.left;
    stack[top++] = left_first ? n.left : n.right;
  }
  return best;
}

namespace {

// Whether segment [p, q] meets triangle (a, b, c) (non-coplanar case; closed triangle and segment).
bool segment_hits_triangle(const glm::dvec3& p, const glm::dvec3& q, const glm::dvec3& a, const glm::dvec3& b,
                           const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double dp = glm::dot(n, p - a), dq = glm::dot(n, q - a);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) return false;
  const glm::dvec3 x = p + (q - p) * (dp / (dp - dq));
  // Inside test with edge functions, all of one sign (closed).
  const double e0 = glm::dot(glm::cross(b - a, x - a), n), e1 = glm::dot(glm::cross(c - b, x - b), n),
               e2 = glm::dot(glm::cross(a - c, x - c), n);
  return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

}  // namespace

bool triangles_intersect(const glm::dvec3 t0[3], const glm::dvec3 t1[3]) {
  for (int k = 0; k < 3; ++k) {
    if (segment_hits_triangle(t0[k], t0[(k + 1) % 3], t1[0], t1[1], t1[2])) return true;
    if (segment_hits_triangle(t1[k], t1[(k + 1) % 3], t0[0], t0[1], t0[2])) return true;
  }
  return false;
}

std::vector<std::pair<uint32_t, uint32_t>> self_intersections(const TriMesh& mesh, const std::vector<bool>& consider) {
  std::vector<std::pair<uint32_t, uint32_t>> out;
  const size_t nt = mesh.triangles.size();
  if (nt < 2) return out;
  auto used = [&](size_t i) { return consider.empty() || consider[i]; };
  // Cell size: twice the mean edge length of the considered triangles.
  double edge_sum = 0;
  size_t edge_count = 0;
  for (size_t i = 0; i < nt; ++i) {
    if (!used(i)) continue;
    const glm::uvec3& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k)
      edge_sum += glm::length(glm::dvec3(mesh.positions[t[k]]) - glm::dvec3(mesh.positions[t[(k + 1) % 3]])),
          ++edge_count;
  }
  if (edge_count == 0) return out;
  const double cell = std::max(2 * edge_sum / double(edge_count), 1e-12);
  const glm::dvec3 origin = mesh.bbox_min();
  auto key = [](const glm::ivec3& c) {
    return (uint64_t(uint32_t(c.x) & 0x1FFFFF) << 42) | (uint64_t(uint32_t(c.y) & 0x1FFFFF) << 21) |
           uint64_t(uint32_t(c.z) & 0x1FFFFF);
  };
  std::vector<glm::dvec3> lo(nt), hi(nt);
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells;
  for (size_t i = 0; i < nt; ++i) {
    if (!used(i)) continue;
    const glm::uvec3& t = mesh.triangles[i];
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    lo[i] = glm::min(a, glm::min(b, c)), hi[i] = glm::max(a, glm::max(b, c));
    const glm::ivec3 c0 = glm::ivec3(glm::floor((lo[i] - origin) / cell)),
                     c1 = glm::ivec3(glm::floor((hi[i] - origin) / cell));
    for (int z = c0.z; z <= c1.z; ++z)
      for (int y = c0.y; y <= c1.y; ++y)
        for (int x = c0.x; x <= c1.x; ++x) cells[key({x, y, z})].push_back(uint32_t(i));
  }
  for (const auto& [k, list] : cells) {
    for (size_t p = 0; p < list.size(); ++p)
      for (size_t q = p + 1; q < list.size(); ++q) {
        uint32_t i = list[p], j = list[q];
        if (i > j) std::swap(i, j);
        // Count the pair only in the cell holding the low corner of the two boxes' overlap.
        const glm::dvec3 olo = glm::max(lo[i], lo[j]), ohi = glm::min(hi[i], hi[j]);
        if (olo.x > ohi.x || olo.y > ohi.y || olo.z > ohi.z) continue;
        if (key(glm::ivec3(glm::floor((olo - origin) / cell))) != k) continue;
        const glm::uvec3 &ti = mesh.triangles[i], &tj = mesh.triangles[j];
        bool shared = false;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) shared = shared || ti[a] == tj[b];
        if (shared) continue;
        const glm::dvec3 A[3] = {glm::dvec3(mesh.positions[ti.x]), glm::dvec3(mesh.positions[ti.y]),
                                 glm::dvec3(mesh.positions[ti.z])};
        const glm::dvec3 B[3] = {glm::dvec3(mesh.positions[tj.x]), glm::dvec3(mesh.positions[tj.y]),
                                 glm::dvec3(mesh.positions[tj.z])};
        if (triangles_intersect(A, B)) out.emplace_back(i, j);
      }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace aiw
