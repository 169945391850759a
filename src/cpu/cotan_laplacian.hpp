// The cotangent Laplacian of a triangle mesh and its mixed Voronoi vertex areas (Meyer et al. 2003), the
// surface operator of the heat weights (cpu/heat_weights.hpp). As in Blender's mesh Laplacian, a triangle adds
// cot(angle opposite edge ij) / (number of triangles on edge ij) to edge ij's weight, so a manifold edge
// weighs (cot a + cot b) / 2 and a border edge cot a; degenerate triangles add nothing.
#pragma once
#include <cstdint>
#include <vector>

#include "core/mesh.hpp"

namespace aiw {

struct CotanLaplacian {
  struct Entry {
    uint32_t row, col;
    double value;
  };
  // Symmetric positive semi-definite L (L_ii = sum of edge weights, L_ij = -edge weight), as (row, col, value)
  // triplets, each edge once per direction and each diagonal once, in a fixed order.
  std::vector<Entry> entries;
  std::vector<double> area;  // per vertex: its mixed Voronoi area (0 for a vertex on no triangle)
};

CotanLaplacian cotan_laplacian(const TriMesh& mesh);

}  // namespace aiw
