#include "anatomy/mesh_measure.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

#include "cpu/lbs.hpp"

namespace aiw {
namespace {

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
    if (n == 1)
      ++topo.boundary_edges;
    else if (n > 2)
      ++topo.nonmanifold_edges;
    else if (u.forward != 1)
      ++topo.misoriented_edges;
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

}  // namespace aiw
