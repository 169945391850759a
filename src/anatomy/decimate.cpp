#include "anatomy/decimate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <unordered_map>

#include "anatomy/mesh_edit.hpp"

namespace aiw {
namespace {

// Symmetric 4x4 quadric as its 10 upper-triangle entries.
struct Quadric {
  double a[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  static Quadric plane(const glm::dvec3& n, double d, double w) {
    Quadric q;
    const double p[4] = {n.x, n.y, n.z, d};
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) q.a[k++] = w * p[i] * p[j];
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    for (int i = 0; i < 10; ++i) a[i] += o.a[i];
    return *this;
  }
  // [xx xy xz xw yy yz yw zz zw ww]
  double eval(const glm::dvec3& v) const {
    return a[0] * v.x * v.x + 2 * a[1] * v.x * v.y + 2 * a[2] * v.x * v.z + 2 * a[3] * v.x + a[4] * v.y * v.y +
           2 * a[5] * v.y * v.z + 2 * a[6] * v.y + a[7] * v.z * v.z + 2 * a[8] * v.z + a[9];
  }
  bool optimum(glm::dvec3& out) const {
    const glm::dmat3 A(a[0], a[1], a[2], a[1], a[4], a[5], a[2], a[5], a[7]);
    const double det = glm::determinant(A);
    const double norm = std::abs(a[0]) + std::abs(a[4]) + std::abs(a[7]);
    if (!(std::abs(det) > 1e-9 * norm * norm * norm) || norm <= 0) return false;
    out = -(glm::inverse(A) * glm::dvec3(a[3], a[6], a[8]));
    return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z);
  }
};

double quality(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const double area2 = glm::length(glm::cross(b - a, c - a));  // twice the area
  const double e = glm::dot(b - a, b - a) + glm::dot(c - b, c - b) + glm::dot(a - c, a - c);
  return e > 0 ? 2 * std::sqrt(3.0) * area2 / e : 0;  // 1 for an equilateral triangle
}

struct Candidate {
  double cost;
  uint32_t a, b;
  uint32_t stamp_a, stamp_b;
  glm::dvec3 target;
  bool operator<(const Candidate& o) const { return cost > o.cost; }  // min-heap
};

// Edge collapses on one mesh: positions, faces, per-vertex face lists and quadrics, the candidate heap.
struct Decimator {
  std::vector<glm::dvec3> pos;
  std::vector<glm::uvec3> faces;
  std::vector<bool> face_alive;
  std::vector<std::vector<uint32_t>> vf;  // per vertex: the faces that use it (dead ones dropped lazily)
  std::vector<Quadric> Q;
  std::vector<bool> locked;     // on an open boundary
  std::vector<uint32_t> stamp;  // bumped when a vertex's neighbourhood changes
  std::vector<bool> removed;
  std::priority_queue<Candidate> heap;
  size_t alive = 0;

  explicit Decimator(const TriMesh& mesh) {
    const size_t nv = mesh.positions.size();
    pos.resize(nv);
    for (size_t i = 0; i < nv; ++i) pos[i] = glm::dvec3(mesh.positions[i]);
    faces = mesh.triangles;
    face_alive.assign(faces.size(), true);
    vf.resize(nv);
    for (uint32_t f = 0; f < faces.size(); ++f)
      for (int k = 0; k < 3; ++k) vf[faces[f][k]].push_back(f);
    Q.resize(nv);
    for (const auto& t : faces) {
      const glm::dvec3 n = glm::cross(pos[t.y] - pos[t.x], pos[t.z] - pos[t.x]);
      const double l = glm::length(n);
      if (!(l > 0)) continue;
      const Quadric q = Quadric::plane(n / l, -glm::dot(n / l, pos[t.x]), 0.5 * l);  // area-weighted
      for (int k = 0; k < 3; ++k) Q[t[k]] += q;
    }
    locked.assign(nv, false);
    std::unordered_map<uint64_t, int> uses;
    for (const auto& t : faces)
      for (int k = 0; k < 3; ++k) {
        uint32_t a = t[k], b = t[(k + 1) % 3];
        if (a > b) std::swap(a, b);
        ++uses[(uint64_t(a) << 32) | b];
      }
    for (const auto& [key, n] : uses)
      if (n != 2) locked[key >> 32] = true, locked[key & 0xFFFFFFFFu] = true;
    stamp.assign(nv, 0);
    removed.assign(nv, false);
    alive = faces.size();
  }

  void neighbours(uint32_t v, std::vector<uint32_t>& out) const {
    out.clear();
    for (uint32_t f : vf[v])
      if (face_alive[f])
        for (int k = 0; k < 3; ++k)
          if (faces[f][k] != v) out.push_back(faces[f][k]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  void push(uint32_t a, uint32_t b) {
    if (locked[a] || locked[b]) return;
    Quadric q = Q[a];
    q += Q[b];
    glm::dvec3 p = 0.5 * (pos[a] + pos[b]);  // kept if every candidate evaluates to NaN
    if (!q.optimum(p) || glm::length(p - 0.5 * (pos[a] + pos[b])) > 2 * glm::length(pos[a] - pos[b])) {
      const glm::dvec3 options[3] = {pos[a], pos[b], 0.5 * (pos[a] + pos[b])};
      double best = INFINITY;
      for (const auto& o : options)
        if (q.eval(o) < best) best = q.eval(o), p = o;
    }
    heap.push({std::max(0.0, q.eval(p)), a, b, stamp[a], stamp[b], p});
  }

  // Link condition: exactly two common neighbours, the apexes of the edge's two triangles; and no
  // vertex left with valence 2 (or a tetrahedron). na, nb: the neighbours of a and b.
  bool link_ok(uint32_t a, uint32_t b, const std::vector<uint32_t>& na, const std::vector<uint32_t>& nb) const {
    if (!std::binary_search(na.begin(), na.end(), b)) return false;
    std::vector<uint32_t> common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    int shared_faces = 0;
    for (uint32_t f : vf[a])
      if (face_alive[f] && (faces[f].x == b || faces[f].y == b || faces[f].z == b)) ++shared_faces;
    if (common.size() != 2 || shared_faces != 2) return false;
    return na.size() > 3 && nb.size() > 3;
  }

  // No flipped triangle, and the worst triangle around the edge gets no worse than it was (or than 0.2).
  bool geometry_ok(const Candidate& c) const {
    const uint32_t a = c.a, b = c.b;
    double worst_before = 1, worst_after = 1;
    for (uint32_t v : {a, b}) {
      for (uint32_t f : vf[v]) {
        if (!face_alive[f]) continue;
        const glm::uvec3& t = faces[f];
        const bool has_a = t.x == a || t.y == a || t.z == a, has_b = t.x == b || t.y == b || t.z == b;
        worst_before = std::min(worst_before, quality(pos[t.x], pos[t.y], pos[t.z]));
        if (has_a && has_b) continue;  // collapses away
        glm::dvec3 p[3], q[3];
        for (int k = 0; k < 3; ++k) p[k] = pos[t[k]], q[k] = (t[k] == a || t[k] == b) ? c.target : pos[t[k]];
        const glm::dvec3 n0 = glm::cross(p[1] - p[0], p[2] - p[0]), n1 = glm::cross(q[1] - q[0], q[2] - q[0]);
        const double l0 = glm::length(n0), l1 = glm::length(n1);
        if (!(l1 > 0) || (l0 > 0 && glm::dot(n0, n1) < 0.35 * l0 * l1)) return false;
        worst_after = std::min(worst_after, quality(q[0], q[1], q[2]));
      }
    }
    return !(worst_after < std::min(0.2, worst_before));
  }

  // Collapses b into a at c.target and re-pushes the edges whose cost may have changed.
  void collapse(const Candidate& c, std::vector<uint32_t>& na, std::vector<uint32_t>& nb) {
    const uint32_t a = c.a, b = c.b;
    for (uint32_t f : vf[b]) {
      if (!face_alive[f]) continue;
      glm::uvec3& t = faces[f];
      if (t.x == a || t.y == a || t.z == a) {
        face_alive[f] = false;
        --alive;
        continue;
      }
      for (int k = 0; k < 3; ++k)
        if (t[k] == b) t[k] = a;
      vf[a].push_back(f);
    }
    vf[b].clear();
    removed[b] = true;
    pos[a] = c.target;
    Q[a] += Q[b];
    ++stamp[a];
    std::vector<uint32_t> live;
    for (uint32_t f : vf[a])
      if (face_alive[f]) live.push_back(f);
    vf[a] = std::move(live);
    neighbours(a, na);
    for (uint32_t w : na) ++stamp[w];
    for (uint32_t w : na) {
      // Re-push every edge around a's neighbours whose cost may have changed (their stamps moved).
      neighbours(w, nb);
      for (uint32_t x : nb)
        if (w < x || std::find(na.begin(), na.end(), x) == na.end()) push(w, x);
    }
  }
};

}  // namespace

TriMesh decimate_quadric(const TriMesh& input, size_t target) {
  const TriMesh mesh = compact_vertices(input);
  const size_t nv = mesh.positions.size();
  Decimator d(mesh);
  std::vector<uint32_t> na, nb;
  for (uint32_t v = 0; v < nv; ++v) {
    d.neighbours(v, na);
    for (uint32_t w : na)
      if (v < w) d.push(v, w);
  }
  while (d.alive > target && !d.heap.empty()) {
    const Candidate c = d.heap.top();
    d.heap.pop();
    if (d.removed[c.a] || d.removed[c.b] || d.stamp[c.a] != c.stamp_a || d.stamp[c.b] != c.stamp_b) continue;
    d.neighbours(c.a, na), d.neighbours(c.b, nb);
    if (!d.link_ok(c.a, c.b, na, nb) || !d.geometry_ok(c)) continue;
    d.collapse(c, na, nb);
  }
  TriMesh out;
  out.positions.resize(nv);
  for (size_t i = 0; i < nv; ++i) out.positions[i] = glm::vec3(d.pos[i]);
  for (size_t f = 0; f < d.faces.size(); ++f)
    if (d.face_alive[f]) out.triangles.push_back(d.faces[f]);
  return compact_vertices(out);
}

}  // namespace aiw
