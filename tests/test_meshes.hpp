// Analytic test meshes (outward-facing, counter-clockwise) shared by the voxelizer tests of both paths:
// an axis-aligned box, a UV sphere and a torus; and the small grids the voxel tests use.
#pragma once
#include <cmath>
#include <glm/glm.hpp>

#include "core/grid.hpp"
#include "core/mesh.hpp"

namespace aiw::test {

constexpr double kPi = 3.14159265358979323846;

// A grid of unit voxels at the origin (position L/64 is lattice point L).
inline GridSpec unit_grid(const glm::ivec3& dims) {
  GridSpec g;
  g.dims = dims;
  return g;
}
inline GridSpec unit_grid(int n) { return unit_grid(glm::ivec3(n)); }
// The bind's grid for a mesh at a resolution.
inline GridSpec grid_for(const TriMesh& m, int resolution) { return make_grid(m.bbox_min(), m.bbox_max(), resolution); }
// Whether voxel c lies on the grid's outer layer (traversable voxels must not).
inline bool on_border(const GridSpec& g, const glm::ivec3& c) {
  return glm::any(glm::equal(c, glm::ivec3(0))) || glm::any(glm::equal(c, g.dims - 1));
}

inline TriMesh box_mesh(const glm::dvec3& lo, const glm::dvec3& hi) {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back(glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z));
  const unsigned quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

inline TriMesh uv_sphere(double radius, unsigned slices, unsigned stacks) {
  TriMesh m;
  m.positions.push_back(glm::vec3(0, 0, radius));  // north pole: 0
  for (unsigned j = 1; j < stacks; ++j) {
    const double theta = kPi * j / stacks;
    for (unsigned i = 0; i < slices; ++i) {
      const double phi = 2 * kPi * i / slices;
      m.positions.push_back(glm::vec3(radius * std::sin(theta) * std::cos(phi),
                                      radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta)));
    }
  }
  const unsigned south = unsigned(m.positions.size());
  m.positions.push_back(glm::vec3(0, 0, -radius));
  auto ring = [&](unsigned j, unsigned i) { return 1 + (j - 1) * slices + i % slices; };
  for (unsigned i = 0; i < slices; ++i) m.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
  for (unsigned j = 1; j + 1 < stacks; ++j)
    for (unsigned i = 0; i < slices; ++i) {
      m.triangles.push_back({ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)});
      m.triangles.push_back({ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)});
    }
  for (unsigned i = 0; i < slices; ++i) m.triangles.push_back({south, ring(stacks - 1, i + 1), ring(stacks - 1, i)});
  return m;
}

inline TriMesh torus(double R, double r, unsigned nu, unsigned nv) {
  TriMesh m;
  for (unsigned i = 0; i < nu; ++i)
    for (unsigned j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      m.positions.push_back(
          glm::vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)));
    }
  auto at = [&](unsigned i, unsigned j) { return (i % nu) * nv + j % nv; };
  for (unsigned i = 0; i < nu; ++i)
    for (unsigned j = 0; j < nv; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

}  // namespace aiw::test
