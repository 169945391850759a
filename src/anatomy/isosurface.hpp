// Iso-surface extraction: marching tetrahedra on a regular grid of samples.
//
// Each grid cube is split into the 6 tetrahedra of the Freudenthal (Kuhn) subdivision, which all share
// the cube's main diagonal, so neighbouring cubes split their common face the same way. The surface
// is the zero set of the piecewise-linear interpolant of the samples on these tetrahedra, so it is a
// closed, consistently oriented 2-manifold without self-intersections whenever the samples on the
// grid's border are "outside" (>= iso): no case table, no ambiguous faces, no cracks (marching cubes'
// classic case table cannot promise that). "Inside" is f < iso; the triangles face towards larger f.
// Each output vertex lies on a tetrahedron edge; its position along the edge is clamped to
// [1e-3, 1 - 1e-3] so that a sample exactly at the iso value never collapses a triangle.
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "anatomy/voxel_ops.hpp"
#include "core/mesh.hpp"

namespace aiw {

// samples[block.index(i,j,k)] is the field at origin + (i,j,k) * spacing.
TriMesh marching_tetrahedra(const VoxelBlock& block, const std::vector<float>& samples, const glm::dvec3& origin,
                            double spacing, float iso = 0.0f);

}  // namespace aiw
