#include "anatomy/mesh_ops.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <unordered_map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "cpu/lbs_normals.hpp"

namespace aiw {
namespace {

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace

TriMesh compact_vertices(const TriMesh& mesh) {
  TriMesh out;
  std::vector<uint32_t> remap(mesh.positions.size(), UINT32_MAX);
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    glm::uvec3 nt;
    for (int k = 0; k < 3; ++k) {
      uint32_t& r = remap[t[k]];
      if (r == UINT32_MAX) {
        r = uint32_t(out.positions.size());
        out.positions.push_back(mesh.positions[t[k]]);
      }
      nt[k] = r;
    }
    out.triangles.push_back(nt);
  }
  return out;
}

TriMesh weld_vertices(const TriMesh& mesh, double tolerance) {
  const double cell = std::max(tolerance, 1e-30);
  std::unordered_map<uint64_t, std::vector<uint32_t>> buckets;  // cell -> representative vertices
  auto cell_of = [&](const glm::dvec3& p) { return glm::i64vec3(glm::floor(p / cell)); };
  auto key = [](const glm::i64vec3& c) {
    return (uint64_t(c.x & 0x1FFFFF) << 42) | (uint64_t(c.y & 0x1FFFFF) << 21) | uint64_t(c.z & 0x1FFFFF);
  };
  std::vector<uint32_t> remap(mesh.positions.size());
  std::vector<glm::vec3> reps;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::dvec3 p(mesh.positions[i]);
    const glm::i64vec3 c = cell_of(p);
    uint32_t found = UINT32_MAX;
    for (int dz = -1; dz <= 1 && found == UINT32_MAX; ++dz)
      for (int dy = -1; dy <= 1 && found == UINT32_MAX; ++dy)
        for (int dx = -1; dx <= 1 && found == UINT32_MAX; ++dx) {
          auto it = buckets.find(key(c + glm::i64vec3(dx, dy, dz)));
          if (it == buckets.end()) continue;
          for (uint32_t r : it->second)
            if (glm::length(glm::dvec3(reps[r]) - p) <= tolerance) {
              found = r;
              break;
            }
        }
    if (found == UINT32_MAX) {
      found = uint32_t(reps.size());
      reps.push_back(mesh.positions[i]);
      buckets[key(c)].push_back(found);
    }
    remap[i] = found;
  }
  TriMesh welded;
  welded.positions = std::move(reps);
  std::unordered_map<uint64_t, std::vector<glm::uvec3>> seen;  // by smallest two indices, for duplicates
  for (const auto& t : mesh.triangles) {
    glm::uvec3 n(remap[t.x], remap[t.y], remap[t.z]);
    if (n.x == n.y || n.y == n.z || n.x == n.z) continue;
    // Rotate so the smallest index comes first (keeps the winding).
    while (n.x > n.y || n.x > n.z) n = glm::uvec3(n.y, n.z, n.x);
    auto& list = seen[edge_key(n.x, n.y) ^ (uint64_t(n.z) * 0x9E3779B97F4A7C15ull)];
    if (std::find(list.begin(), list.end(), n) != list.end()) continue;
    list.push_back(n);
    welded.triangles.push_back(n);
  }
  return compact_vertices(welded);
}

TriMesh clip_by_centroid(const TriMesh& mesh, int axis, double lo, double hi) {
  TriMesh kept;
  kept.positions = mesh.positions;
  for (const auto& t : mesh.triangles) {
    const double c = (double(mesh.positions[t.x][axis]) + mesh.positions[t.y][axis] + mesh.positions[t.z][axis]) / 3.0;
    if (c >= lo && c <= hi) kept.triangles.push_back(t);
  }
  return compact_vertices(kept);
}

TriMesh transformed(const TriMesh& mesh, const glm::dmat4& m) {
  TriMesh out = mesh;
  for (auto& p : out.positions) p = glm::vec3(glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0)));
  if (glm::determinant(glm::dmat3(m)) < 0)
    for (auto& t : out.triangles) std::swap(t.y, t.z);
  return out;
}

double signed_volume(const TriMesh& mesh) {
  // Relative to the bounding-box centre, so that far-away meshes do not lose precision.
  const glm::dvec3 c = 0.5 * (mesh.bbox_min() + mesh.bbox_max());
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a = glm::dvec3(mesh.positions[t.x]) - c, b = glm::dvec3(mesh.positions[t.y]) - c,
                     d = glm::dvec3(mesh.positions[t.z]) - c;
    v += glm::dot(a, glm::cross(b, d));
  }
  return v / 6.0;
}

double surface_area(const TriMesh& mesh) {
  double s = 0;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), d(mesh.positions[t.z]);
    s += 0.5 * glm::length(glm::cross(b - a, d - a));
  }
  return s;
}

std::vector<glm::vec3> vertex_normals(const TriMesh& mesh) { return vertex_normals(mesh.positions, mesh.triangles); }

EdgeTopology edge_topology(const TriMesh& mesh) {
  EdgeTopology topo;
  struct Use {
    uint32_t forward = 0, backward = 0;  // a->b with a < b, and b->a
  };
  std::unordered_map<uint64_t, Use> uses;
  uses.reserve(mesh.triangles.size() * 2);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      Use& u = uses[edge_key(a, b)];
      (a < b ? u.forward : u.backward)++;
    }
  topo.edges = uses.size();
  for (const auto& [key, u] : uses) {
    const uint32_t n = u.forward + u.backward;
    if (n == 1) ++topo.boundary_edges;
    else if (n > 2) ++topo.nonmanifold_edges;
    else if (u.forward != 1) ++topo.misoriented_edges;
  }
  // Components: triangles joined through shared edges.
  UnionFind tri_sets(mesh.triangles.size());
  std::unordered_map<uint64_t, uint32_t> first_triangle;
  first_triangle.reserve(uses.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const uint64_t e = edge_key(mesh.triangles[i][k], mesh.triangles[i][(k + 1) % 3]);
      auto [it, inserted] = first_triangle.emplace(e, uint32_t(i));
      if (!inserted) tri_sets.unite(uint32_t(i), it->second);
    }
  for (size_t i = 0; i < mesh.triangles.size(); ++i) topo.components += tri_sets.find(uint32_t(i)) == i;
  // Non-manifold vertices: the triangles around a vertex must form one fan (joined through edges
  // that contain the vertex).
  std::vector<std::vector<uint32_t>> around(mesh.positions.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) around[mesh.triangles[i][k]].push_back(uint32_t(i));
  for (size_t v = 0; v < around.size(); ++v) {
    const auto& tris = around[v];
    if (tris.size() < 2) continue;
    std::vector<uint32_t> parent(tris.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    std::map<uint32_t, uint32_t> by_other;  // other vertex of an edge through v -> first local triangle
    for (uint32_t li = 0; li < tris.size(); ++li) {
      const glm::uvec3& t = mesh.triangles[tris[li]];
      for (int k = 0; k < 3; ++k) {
        if (t[k] == v) continue;
        auto [it, inserted] = by_other.emplace(t[k], li);
        if (!inserted) parent[find(li)] = find(it->second);
      }
    }
    size_t fans = 0;
    for (uint32_t li = 0; li < tris.size(); ++li) fans += find(li) == li;
    if (fans > 1) ++topo.nonmanifold_vertices;
  }
  const double diag2 = glm::dot(mesh.bbox_max() - mesh.bbox_min(), mesh.bbox_max() - mesh.bbox_min());
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), d(mesh.positions[t.z]);
    if (glm::length(glm::cross(b - a, d - a)) <= 1e-12 * diag2) ++topo.degenerate_triangles;
  }
  return topo;
}

void taubin_smooth(TriMesh& mesh, int iterations, double lambda, double mu) {
  const size_t n = mesh.positions.size();
  std::vector<std::vector<uint32_t>> nb(n);
  std::unordered_map<uint64_t, int> edge_uses;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      nb[a].push_back(b), nb[b].push_back(a);
      ++edge_uses[edge_key(a, b)];
    }
  std::vector<bool> fixed(n, false);
  for (const auto& [key, count] : edge_uses)
    if (count == 1) fixed[key >> 32] = true, fixed[key & 0xFFFFFFFFu] = true;
  for (auto& list : nb) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  std::vector<glm::dvec3> p(n), q(n);
  for (size_t i = 0; i < n; ++i) p[i] = glm::dvec3(mesh.positions[i]);
  auto step = [&](double factor) {
    for (size_t i = 0; i < n; ++i) {
      if (fixed[i] || nb[i].empty()) {
        q[i] = p[i];
        continue;
      }
      glm::dvec3 avg(0.0);
      for (uint32_t j : nb[i]) avg += p[j];
      avg /= double(nb[i].size());
      q[i] = p[i] + factor * (avg - p[i]);
    }
    std::swap(p, q);
  };
  for (int it = 0; it < iterations; ++it) step(lambda), step(mu);
  for (size_t i = 0; i < n; ++i) mesh.positions[i] = glm::vec3(p[i]);
}

TriMesh convex_hull(const std::vector<glm::dvec3>& input) {
  if (input.size() < 4) fail(ErrorKind::Input, "convex hull: fewer than 4 points");
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : input) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double scale = std::max(glm::length(hi - lo), 1e-300);
  const double eps = 1e-10 * scale;
  std::vector<glm::dvec3> pts = input;
  // Initial tetrahedron from extreme points.
  size_t i0 = 0;
  for (size_t i = 1; i < pts.size(); ++i)
    if (pts[i].x < pts[i0].x) i0 = i;
  size_t i1 = i0;
  for (size_t i = 0; i < pts.size(); ++i)
    if (glm::length(pts[i] - pts[i0]) > glm::length(pts[i1] - pts[i0])) i1 = i;
  const glm::dvec3 axis = pts[i1] - pts[i0];
  size_t i2 = i0;
  double best = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double d = glm::length(glm::cross(axis, pts[i] - pts[i0]));
    if (d > best) best = d, i2 = i;
  }
  const glm::dvec3 n012 = glm::cross(axis, pts[i2] - pts[i0]);
  size_t i3 = i0;
  best = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double d = std::abs(glm::dot(n012, pts[i] - pts[i0]));
    if (d > best) best = d, i3 = i;
  }
  if (glm::length(axis) <= eps || glm::length(n012) <= eps * scale || best <= eps * scale * scale)
    fail(ErrorKind::Input, "convex hull: the points do not span three dimensions");

  struct Face {
    uint32_t v[3];
    glm::dvec3 n;
    double d;
    bool alive;
  };
  std::vector<Face> faces;
  const glm::dvec3 inside = (pts[i0] + pts[i1] + pts[i2] + pts[i3]) / 4.0;
  auto add_face = [&](uint32_t a, uint32_t b, uint32_t c) {
    Face f{{a, b, c}, glm::cross(pts[b] - pts[a], pts[c] - pts[a]), 0, true};
    if (glm::dot(f.n, inside - pts[a]) > 0) std::swap(f.v[1], f.v[2]), f.n = -f.n;
    const double l = glm::length(f.n);
    f.n = l > 0 ? f.n / l : f.n;
    f.d = glm::dot(f.n, pts[f.v[0]]);
    faces.push_back(f);
  };
  const uint32_t t[4] = {uint32_t(i0), uint32_t(i1), uint32_t(i2), uint32_t(i3)};
  add_face(t[0], t[1], t[2]), add_face(t[0], t[1], t[3]), add_face(t[0], t[2], t[3]), add_face(t[1], t[2], t[3]);
  // Deterministic shuffled insertion order.
  std::vector<uint32_t> order(pts.size());
  std::iota(order.begin(), order.end(), 0u);
  uint64_t s = 0x9E3779B97F4A7C15ull;
  for (size_t i = order.size(); i > 1; --i) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    std::swap(order[i - 1], order[s % i]);
  }
  std::vector<uint32_t> visible;
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (uint32_t pi : order) {
    if (pi == t[0] || pi == t[1] || pi == t[2] || pi == t[3]) continue;
    const glm::dvec3& p = pts[pi];
    visible.clear();
    for (uint32_t f = 0; f < faces.size(); ++f)
      if (faces[f].alive && glm::dot(faces[f].n, p) - faces[f].d > eps) visible.push_back(f);
    if (visible.empty()) continue;
    edges.clear();
    for (uint32_t f : visible) {
      faces[f].alive = false;
      for (int k = 0; k < 3; ++k) edges[{faces[f].v[k], faces[f].v[(k + 1) % 3]}]++;
    }
    for (const auto& [e, count] : edges) {
      if (edges.count({e.second, e.first})) continue;  // interior to the visible region
      Face f{{e.first, e.second, pi}, glm::cross(pts[e.second] - pts[e.first], p - pts[e.first]), 0, true};
      const double l = glm::length(f.n);
      f.n = l > 0 ? f.n / l : f.n;
      f.d = glm::dot(f.n, pts[e.first]);
      faces.push_back(f);
    }
    // Drop dead faces now and then to keep the scan short.
    if (faces.size() > 4096 && faces.size() > 4 * size_t(std::count_if(faces.begin(), faces.end(), [](const Face& f) {
          return f.alive;
        })))
      faces.erase(std::remove_if(faces.begin(), faces.end(), [](const Face& f) { return !f.alive; }), faces.end());
  }
  TriMesh hull;
  hull.positions.reserve(pts.size());
  for (const auto& p : pts) hull.positions.push_back(glm::vec3(p));
  for (const auto& f : faces)
    if (f.alive) hull.triangles.push_back({f.v[0], f.v[1], f.v[2]});
  return compact_vertices(hull);
}

TriMesh clipped_convex_hull(const std::vector<glm::dvec3>& points, const glm::dvec3& n, double d) {
  const TriMesh hull = convex_hull(points);
  std::vector<glm::dvec3> kept;
  for (const auto& p : hull.positions)
    if (glm::dot(n, glm::dvec3(p)) <= d) kept.push_back(glm::dvec3(p));
  for (const auto& t : hull.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 a(hull.positions[t[k]]), b(hull.positions[t[(k + 1) % 3]]);
      const double sa = glm::dot(n, a) - d, sb = glm::dot(n, b) - d;
      if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) kept.push_back(a + (b - a) * (sa / (sa - sb)));
    }
  return convex_hull(kept);
}

void save_obj(const TriMesh& mesh, const std::string& path, const std::string& header, int decimals) {
  std::string out;
  out.reserve(mesh.positions.size() * 32 + mesh.triangles.size() * 24 + header.size() + 64);
  size_t start = 0;
  while (start < header.size()) {
    size_t end = header.find('\n', start);
    if (end == std::string::npos) end = header.size();
    out += "# " + header.substr(start, end - start) + "\n";
    start = end + 1;
  }
  char line[160];
  for (const auto& p : mesh.positions) {
    std::snprintf(line, sizeof line, "v %.*f %.*f %.*f\n", decimals, double(p.x), decimals, double(p.y), decimals,
                  double(p.z));
    out += line;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(line, sizeof line, "f %u %u %u\n", t.x + 1, t.y + 1, t.z + 1);
    out += line;
  }
  write_file_atomically(path, out);
}

}  // namespace aiw
