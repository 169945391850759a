// Voxelization entry points (see voxelize.hpp): snapping a mesh to the lattice, and the skin and
// occupancy classifications built from mark_boundary (voxelize_boundary.cpp) and interior_votes
// (voxelize_interior.cpp).
#include "cpu/voxelize.hpp"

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

}  // namespace

void check_lattice_bounds(const GridSpec& grid, const std::vector<LatticeTriangle>& triangles) {
  for (int i = 0; i < 3; ++i)
    if (grid.dims[i] < 1 || grid.dims[i] > kMaxGridDim)
      fail(ErrorKind::Internal, "a voxel grid dimension is outside 1.." + std::to_string(kMaxGridDim));
  for (const auto& t : triangles)
    if (!within_lattice_limit(t.v[0]) || !within_lattice_limit(t.v[1]) || !within_lattice_limit(t.v[2]))
      fail(ErrorKind::Internal, "a lattice triangle has a coordinate beyond kLatticeLimit; snap it with snap_triangles");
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
    out.push_back({{snapped[tri.x], snapped[tri.y], snapped[tri.z]}});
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

std::vector<uint8_t> voxelize_occupancy(const GridSpec& grid, const TriMesh& mesh) {
  const std::vector<LatticeTriangle> triangles = snap_triangles(grid, mesh);
  std::vector<uint8_t> occupied;
  mark_boundary(grid, triangles, occupied);
  const std::vector<uint8_t> votes = interior_votes(grid, triangles);
  for (size_t i = 0; i < occupied.size(); ++i) occupied[i] = (occupied[i] || interior_by_votes(votes[i])) ? 1 : 0;
  return occupied;
}

}  // namespace aiw
