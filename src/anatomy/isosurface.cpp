#include "anatomy/isosurface.hpp"

#include <algorithm>
#include <unordered_map>

namespace aiw {

namespace {

// Corner c of a cube: offset (c & 1, (c >> 1) & 1, (c >> 2) & 1).
const int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
glm::ivec3 corner(int c) { return glm::ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1); }

// One marching-tetrahedra pass over a block: vertices shared through their grid edge.
struct TetMesher {
  const VoxelBlock& b;
  const std::vector<float>& f;
  glm::dvec3 origin;
  double spacing;
  float iso;
  TriMesh mesh;
  std::unordered_map<uint64_t, uint32_t> edge_vertex;

  // Samples on the grid's border count as outside, so the surface is always closed.
  bool inside_at(const glm::ivec3& p) const {
    if (p.x == 0 || p.y == 0 || p.z == 0 || p.x == b.dims.x - 1 || p.y == b.dims.y - 1 || p.z == b.dims.z - 1)
      return false;
    return f[b.index(p.x, p.y, p.z)] < iso;
  }
  float value_at(const glm::ivec3& p) const {
    const float v = f[b.index(p.x, p.y, p.z)];
    return inside_at(p) ? v : std::max(v, iso);
  }
  // The vertex on the edge between grid points p and q = p + d, d in {0,1}^3 (every tetrahedron edge
  // of this subdivision goes from a lower to a higher corner in every coordinate).
  uint32_t vertex_on(glm::ivec3 p, glm::ivec3 q) {
    if (p.x > q.x || p.y > q.y || p.z > q.z) std::swap(p, q);
    const glm::ivec3 d = q - p;
    const uint64_t key = uint64_t(b.index(p.x, p.y, p.z)) * 8 + uint64_t(d.x + 2 * d.y + 4 * d.z);
    auto [it, inserted] = edge_vertex.emplace(key, uint32_t(mesh.positions.size()));
    if (inserted) {
      const double fp = value_at(p), fq = value_at(q);
      double t = (double(iso) - fp) / (fq - fp);
      t = std::clamp(t, 1e-3, 1.0 - 1e-3);
      const glm::dvec3 a = origin + glm::dvec3(p) * spacing, c = origin + glm::dvec3(q) * spacing;
      mesh.positions.push_back(glm::vec3(a + t * (c - a)));
    }
    return it->second;
  }
  void emit(const glm::ivec3 (&e)[3][2], const glm::dvec3& out_dir) {
    // Orientation from the edge midpoints: never degenerate, and the same as the actual triangle's.
    glm::dvec3 m[3];
    for (int k = 0; k < 3; ++k) m[k] = 0.5 * glm::dvec3(e[k][0] + e[k][1]);
    const bool flip = glm::dot(glm::cross(m[1] - m[0], m[2] - m[0]), out_dir) < 0;
    glm::uvec3 t(vertex_on(e[0][0], e[0][1]), vertex_on(e[1][0], e[1][1]), vertex_on(e[2][0], e[2][1]));
    if (flip) std::swap(t.y, t.z);
    mesh.triangles.push_back(t);
  }
  // Quad on edges (i0,o0) (i0,o1) (i1,o1) (i1,o0), in cyclic order; both halves are wound alike,
  // decided once from the quad's midpoint normal.
  void emit_quad(const glm::ivec3 (&ins)[4], const glm::ivec3 (&outs)[4], const glm::dvec3& dir) {
    const glm::ivec3 q[4][2] = {{ins[0], outs[0]}, {ins[0], outs[1]}, {ins[1], outs[1]}, {ins[1], outs[0]}};
    glm::dvec3 m[4];
    for (int k = 0; k < 4; ++k) m[k] = 0.5 * glm::dvec3(q[k][0] + q[k][1]);
    const bool flip = glm::dot(glm::cross(m[2] - m[0], m[3] - m[1]), dir) < 0;
    uint32_t v[4];
    for (int k = 0; k < 4; ++k) v[k] = vertex_on(q[k][0], q[k][1]);
    glm::uvec3 t0(v[0], v[1], v[2]), t1(v[0], v[2], v[3]);
    if (flip) std::swap(t0.y, t0.z), std::swap(t1.y, t1.z);
    mesh.triangles.push_back(t0);
    mesh.triangles.push_back(t1);
  }
  // The surface inside one tetrahedron of the cube at `base` (in[c]: corner c is inside).
  void tetrahedron(const glm::ivec3& base, const bool (&in)[8], const int (&tet)[4]) {
    glm::ivec3 ins[4], outs[4];
    int ni = 0, no = 0;
    for (int k = 0; k < 4; ++k) (in[tet[k]] ? ins[ni++] : outs[no++]) = base + corner(tet[k]);
    if (ni == 0 || no == 0) return;
    glm::dvec3 ci(0.0), co(0.0);
    for (int k = 0; k < ni; ++k) ci += glm::dvec3(ins[k]) / double(ni);
    for (int k = 0; k < no; ++k) co += glm::dvec3(outs[k]) / double(no);
    const glm::dvec3 dir = co - ci;
    if (ni == 1) {
      const glm::ivec3 e[3][2] = {{ins[0], outs[0]}, {ins[0], outs[1]}, {ins[0], outs[2]}};
      emit(e, dir);
    } else if (no == 1) {
      const glm::ivec3 e[3][2] = {{ins[0], outs[0]}, {ins[1], outs[0]}, {ins[2], outs[0]}};
      emit(e, dir);
    } else {
      emit_quad(ins, outs, dir);
    }
  }
};

}  // namespace

TriMesh marching_tetrahedra(const VoxelBlock& b, const std::vector<float>& f, const glm::dvec3& origin, double spacing,
                            float iso) {
  TetMesher m{b, f, origin, spacing, iso, {}, {}};
  if (b.dims.x < 2 || b.dims.y < 2 || b.dims.z < 2) return m.mesh;
  m.edge_vertex.reserve(1 << 16);
  for (int z = 0; z + 1 < b.dims.z; ++z)
    for (int y = 0; y + 1 < b.dims.y; ++y)
      for (int x = 0; x + 1 < b.dims.x; ++x) {
        const glm::ivec3 base(x, y, z);
        bool in[8];
        int count = 0;
        for (int c = 0; c < 8; ++c) count += in[c] = m.inside_at(base + corner(c));
        if (count == 0 || count == 8) continue;
        for (const auto& tet : kTets) m.tetrahedron(base, in, tet);
      }
  return std::move(m.mesh);
}

}  // namespace aiw
