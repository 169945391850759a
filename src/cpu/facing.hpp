// Which bone a vertex takes as its nearest in the heat weights (cpu/heat_weights.hpp): the one it faces away
// from. Blender's bone heat divides a vertex's distance to a bone by (cos + 1) / 2, cos between the vertex's
// normal and the direction from the bone to the vertex, so that in a crease (an ankle, an armpit, under a jaw)
// the skin on each side goes to the bone behind it, not to the nearer bone across the crease. aiw uses the
// milder
//
//   s(v, b) = d(v, b) * 2 / (cos + 1 + facing),   facing > 0 (`--facing`, default 1; 0 turns it off)
//
// for the choice only (the heat's H keeps the distance through the body); measured on the dev set (README).
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/mesh.hpp"

namespace aiw {

// Area-weighted vertex normals, all flipped when the mesh's signed volume is negative (an inside-out export),
// so that they point out of the body; zero for a vertex on no triangle.
std::vector<glm::dvec3> outward_vertex_normals(const TriMesh& mesh);

// The selection distances s (row-major vertices x bones, as `distances`, +inf where the bone cannot be the
// vertex's nearest: unreached, or farther than (2 + facing) / facing times the vertex's nearest distance, which
// no cosine can make up for). bone_points: per bone, its source points (voxel centres, the mesh's units); the
// direction is taken from the nearest of them.
std::vector<double> facing_distances(const TriMesh& mesh, const std::vector<double>& distances, int bones,
                                     const std::vector<std::vector<glm::dvec3>>& bone_points, double facing);

}  // namespace aiw
