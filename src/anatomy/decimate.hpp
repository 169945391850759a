// Mesh decimation by quadric-error edge collapse (Garland and Heckbert 1997), for closed manifold
// meshes such as the wrap's iso-surfaces: every collapse keeps the mesh a closed 2-manifold (the link
// condition: the edge's two end vertices share exactly the two neighbours of its two triangles), flips
// no triangle (new normals stay within about 70 degrees of the old ones) and leaves the worst triangle
// around the edge no thinner than it was (or than a quality of 0.2, 1 being equilateral). Edges of open
// boundaries are never collapsed. Raw marching-tetrahedra output is full of slivers: smooth it first
// (taubin_smooth), as the wrap does, or the quality rule stops the decimation early.
#pragma once
#include <cstddef>

#include "core/mesh.hpp"

namespace aiw {

// Collapses edges, cheapest quadric error first, until at most target_triangles remain or no allowed
// collapse is left. Each merged vertex moves to the point that minimizes its quadric (or the best of the
// two ends and the midpoint when that is ill-conditioned).
TriMesh decimate_quadric(const TriMesh& mesh, size_t target_triangles);

}  // namespace aiw
