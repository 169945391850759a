// Which bones a skin vertex can see, for the heat weights' visibility (cpu/heat_weights.hpp, docs/method.md,
// "Visibility"): the straight segment from the vertex to the bone's nearest source voxel centre must not cross
// the skin. A crossing of another connected part of the skin always hides (the body under an outfit, the head
// behind a visor); a crossing of the vertex's own part hides only where the segment also leaves the body, through
// a voxel outside the skin (a lower jaw behind an open mouth, a thigh seen through the crotch), so that a
// segment grazing along the surface between two faces of one part does not.
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "cpu/facing.hpp"
#include "cpu/heat_weights.hpp"
#include "cpu/segment_occlusion.hpp"
#include "cpu/traversal_graph.hpp"

namespace aiw {

// mesh: the welded skin (the grid's units); graph: its traversable voxels; sources: each bone's source voxel
// centre nearest to each vertex (cpu/facing.hpp, as the facing rule left it). Refers to all four arguments, which
// must outlive the predicate. A crossing within one voxel of the segment's end does not count (the source voxel
// centre of a thin part may lie outside it).
BoneVisible bone_visibility(const TriMesh& mesh, const TraversalGraph& graph, const NearestSources& sources,
                            const SegmentOcclusion& occlusion);

}  // namespace aiw
