// Voxelization entry points (see voxelize.hpp): snapping a mesh to the lattice, and the skin and
// occupancy classifications built from mark_boundary (voxelize_boundary.cpp) and interior_votes
// (voxelize_interior.cpp).
#include "cpu/voxelize.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace aiw {

namespace {

bool within_lattice_limit(const glm::i64vec3& p) {
  return std::llabs(p.x) <= kLatticeLimit && std::llabs(p.y) <= kLatticeLimit && std::llabs(p.z) <= kLatticeLimit;
}

// Snaps one vertex, refusing (before any double → int64 conversion) one beyond kLatticeLimit.
glm::i64vec3 snap_vertex(const GridSpec& grid, const glm::dvec3& p, size_t index) {
  const glm::dvec3 q = (p - grid.origin) / grid.width * double(kLatticeUnits);
  const double limit = double(kLatticeLimit);
  if (!(std::abs(q.x) <= limit && std::abs(q.y) <= limit && std::abs(q.z) <= limit))
    fail(ErrorKind::Input, "vertex " + std::to_string(index) +
                               " lies far outside the skin's voxel grid (or is not finite); every mesh of a bind "
                               "must lie near the skin");
  return grid.snap(p);
}

// Maps a sub-task's progress fraction to [begin, begin + span] of the caller's.
std::function<void(double)> sub_progress(const std::function<void(double)>& progress, double begin, double span) {
  if (!progress) return {};
  return [&progress, begin, span](double f) { progress(begin + span * f); };
}

// Whether an edge extends more than kMaxTriangleExtent along some axis.
bool long_edge(const glm::i64vec3& a, const glm::i64vec3& b) {
  const glm::i64vec3 d = b - a;
  return std::llabs(d.x) > kMaxTriangleExtent || std::llabs(d.y) > kMaxTriangleExtent ||
         std::llabs(d.z) > kMaxTriangleExtent;
}

// The lattice point where a long edge is cut: its midpoint rounded down, the same for (a, b) and (b, a).
glm::i64vec3 cut_point(const glm::i64vec3& a, const glm::i64vec3& b) {
  return {floor_div(a.x + b.x, 2), floor_div(a.y + b.y, 2), floor_div(a.z + b.z, 2)};
}

// Appends t to `out`, split until no edge is long: every long edge is cut at its cut_point, and the
// pieces (2, 3 or 4, with t's orientation) are split again. With M the longest axis extent of t's
// edges and L = kMaxTriangleExtent, no piece has an edge longer than max(L, ceil((M + L) / 2)) (halves,
// midpoint to midpoint, a vertex to the midpoint opposite), which is below M unless M = L + 1, and then
// the pieces of the next level are short: the recursion ends within about log2(M - L) + 2 levels.
void split_long(const LatticeTriangle& t, std::vector<LatticeTriangle>& out, int depth = 0) {
  const bool cut[3] = {long_edge(t.v[0], t.v[1]), long_edge(t.v[1], t.v[2]), long_edge(t.v[2], t.v[0])};
  const int n = int(cut[0]) + int(cut[1]) + int(cut[2]);
  if (n == 0) return out.push_back(t);
  if (depth > 64) fail(ErrorKind::Internal, "snap_triangles: splitting a long triangle does not end");
  // rotate so that the cut edges come first: (v0 v1) for one, (v0 v1) and (v1 v2) for two
  int r = 0;
  if (n == 1) r = cut[0] ? 0 : cut[1] ? 1 : 2;
  if (n == 2) r = !cut[2] ? 0 : !cut[0] ? 1 : 2;
  const glm::i64vec3 a = t.v[r], b = t.v[(r + 1) % 3], c = t.v[(r + 2) % 3];
  const glm::i64vec3 ab = cut_point(a, b), bc = cut_point(b, c), ca = cut_point(c, a);
  std::vector<LatticeTriangle> pieces;
  if (n == 1) pieces = {{{a, ab, c}}, {{ab, b, c}}};
  if (n == 2) pieces = {{{ab, b, bc}}, {{a, ab, bc}}, {{a, bc, c}}};
  if (n == 3) pieces = {{{a, ab, ca}}, {{ab, b, bc}}, {{ca, bc, c}}, {{ab, bc, ca}}};
  for (const LatticeTriangle& p : pieces) split_long(p, out, depth + 1);
}

}  // namespace

void check_lattice_bounds(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles) {
  for (int i = 0; i < 3; ++i)
    if (grid.dims[i] < 1 || grid.dims[i] > kMaxGridDim)
      fail(ErrorKind::Internal, "a voxel grid dimension is outside 1.." + std::to_string(kMaxGridDim));
  for (const auto& t : triangles)
    if (!within_lattice_limit(t.v[0]) || !within_lattice_limit(t.v[1]) || !within_lattice_limit(t.v[2]))
      fail(ErrorKind::Internal,
           "a lattice triangle has a coordinate beyond kLatticeLimit; snap it with snap_triangles");
}

std::vector<LatticeTriangle> snap_triangles(const GridSpec& grid, const TriMesh& mesh) {
  std::vector<glm::i64vec3> snapped(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) snapped[i] = snap_vertex(grid, glm::dvec3(mesh.positions[i]), i);
  std::vector<LatticeTriangle> out;
  out.reserve(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    if (tri.x >= snapped.size() || tri.y >= snapped.size() || tri.z >= snapped.size())
      fail(ErrorKind::Input, "triangle " + std::to_string(t) + " refers to a vertex index past the " +
                                 std::to_string(snapped.size()) + " vertices; the file is corrupt");
    if (tri.x == tri.y || tri.y == tri.z || tri.z == tri.x) continue;
    split_long({{snapped[tri.x], snapped[tri.y], snapped[tri.z]}}, out);
  }
  return out;
}

std::vector<VoxelClass> voxelize_skin(const GridSpec& grid, const TriMesh& skin,
                                      const std::function<void(double)>& progress) {
  const std::vector<LatticeTriangle> triangles = snap_triangles(grid, skin);
  std::vector<uint8_t> boundary;
  mark_boundary(grid, triangles, boundary, sub_progress(progress, 0.0, 0.3));
  const std::vector<uint8_t> votes = interior_votes(grid, triangles, sub_progress(progress, 0.3, 0.7));
  std::vector<VoxelClass> classes(boundary.size());
  for (size_t i = 0; i < classes.size(); ++i)
    classes[i] = boundary[i] ? VoxelClass::Boundary
                             : (interior_by_votes(votes[i]) ? VoxelClass::Interior : VoxelClass::Exterior);
  if (progress) progress(1.0);
  return classes;
}

GridWindow mesh_window(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles) {
  GridWindow w;
  w.grid = grid;
  w.grid.dims = glm::ivec3(0);
  if (triangles.empty()) return w;
  glm::i64vec3 lo = triangles[0].v[0], hi = lo;
  for (const auto& t : triangles)
    for (const auto& v : t.v) lo = glm::min(lo, v), hi = glm::max(hi, v);
  glm::ivec3 first, last;
  for (int a = 0; a < 3; ++a) {
    first[a] = int(std::max<int64_t>(0, floor_div(lo[a], kLatticeUnits) - 1));
    last[a] = int(std::min<int64_t>(grid.dims[a] - 1, floor_div(hi[a], kLatticeUnits) + 1));
    if (first[a] > last[a]) return w;  // the triangles miss the grid
  }
  w.first = first;
  w.grid.dims = last - first + 1;
  w.grid.origin = grid.origin + glm::dvec3(first) * grid.width;
  const glm::i64vec3 shift = glm::i64vec3(first) * kLatticeUnits;
  w.triangles = triangles;
  for (auto& t : w.triangles)
    for (auto& v : t.v) v -= shift;
  return w;
}

std::vector<uint8_t> WindowOccupancy::whole(const GridSpec& grid) const {
  std::vector<uint8_t> out(size_t(grid.count()), 0);
  if (size_t(dims.x) * size_t(dims.y) * size_t(dims.z) != values.size())
    fail(ErrorKind::Internal, "WindowOccupancy: the values do not fill the window");
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y) {
      const uint8_t* row = &values[size_t(dims.x) * (size_t(y) + size_t(dims.y) * size_t(z))];
      std::copy(row, row + dims.x, &out[size_t(grid.index(first.x, first.y + y, first.z + z))]);
    }
  return out;
}

WindowOccupancy voxelize_occupancy_window(const GridSpec& grid, const TriMesh& mesh) {
  const GridWindow w = mesh_window(grid, snap_triangles(grid, mesh));
  WindowOccupancy out;
  if (w.empty()) return out;
  out.first = w.first;
  out.dims = w.grid.dims;
  mark_boundary(w.grid, w.triangles, out.values);
  const std::vector<uint8_t> votes = interior_votes(w.grid, w.triangles);
  for (size_t i = 0; i < out.values.size(); ++i) out.values[i] = (out.values[i] || interior_by_votes(votes[i])) ? 1 : 0;
  return out;
}

std::vector<uint8_t> voxelize_occupancy(const GridSpec& grid, const TriMesh& mesh) {
  return voxelize_occupancy_window(grid, mesh).whole(grid);
}

}  // namespace aiw
