// Which bones each skin vertex takes its heat from (the `selection` of cpu/heat_weights.hpp), with the hand-over
// between chains (`--chain-handover A`, docs/method.md, "Hand-over between chains").
//
// The nearest bones are chosen by the facing distance (cpu/facing.hpp) of the voxel distances. Where two bones
// lie in different chains of the skeleton (more than one link apart: the lower leg and the foot that hangs under
// an IK controller at the root, two fingers, a leg and the tail), they do not turn about a shared joint and the
// artist's hand-over from one to the other is a sharp, straight cut; the voxel distances, measured from the
// voxels a bone's segments cross and along voxel paths, place that cut up to a voxel off. So for each vertex the
// nearest bone is also found with A x the straight-line distance to the bones' segments + (1 - A) x the voxel
// distance; when that bone and the voxel-nearest one are more than one link apart, the vertex's row is taken from
// the blend. Parent and child (one link) keep the voxel choice. A = 0 turns it off.
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/mesh.hpp"
#include "cpu/facing.hpp"
#include "rig/bones.hpp"

namespace aiw {

struct HeatBones {
  std::vector<std::vector<Segment>> segments;   // per bone: its segments, the mesh's units (none: use points)
  std::vector<std::vector<glm::dvec3>> points;  // per bone: its source voxel centres, the mesh's units
  std::vector<std::vector<int>> links;          // per bone pair: link distance of their joints (-1: unconnected)
};

// The straight-line distance in the mesh's units from p to bone b's nearest segment point (or, for a bone
// without segments, source voxel centre).
double straight_distance(const HeatBones& bones, size_t b, const glm::dvec3& p);

// Per vertex and bone (row-major, as `distances`): the straight-line distance in voxel widths from the vertex to
// the bone's nearest segment point (or source voxel centre), +inf where `distances` is +inf.
std::vector<double> straight_distances(const TriMesh& mesh, const std::vector<double>& distances,
                                       const HeatBones& bones, double width);

// handover x straight_distances + (1 - handover) x distances: what the hand-over chooses by (before facing).
std::vector<double> blend_distances(const TriMesh& mesh, const std::vector<double>& distances, const HeatBones& bones,
                                    double width, double handover);

// The facing distances of `distances` (cpu/facing.hpp), or `distances` themselves when facing is 0.
std::vector<double> facing_or_plain(const TriMesh& mesh, const std::vector<double>& distances, NearestSources& sources,
                                    double facing);

// The selection rows for the heat weights: facing distances (facing > 0) of the voxel distances, rows replaced as
// above when handover > 0. Empty when both are 0 (the heat weights then choose by the distances themselves).
// `sources` (over bones.points) keeps the nearest source points the facing rule finds.
std::vector<double> heat_selection(const TriMesh& mesh, const std::vector<double>& distances, const HeatBones& bones,
                                   NearestSources& sources, double width, double facing, double handover);

}  // namespace aiw
