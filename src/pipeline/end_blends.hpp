// At the end of a chain a vertex blends two bones, not three (docs/method.md, "Rigs of real game characters",
// rule end-blends).
//
// The part beyond a chain's last weighted joint (a head past the neck, a hand past the wrist, a foot, a tail's
// tip) is about as wide as it is long, so most of its voxels lie about as far from the grandparent's bone as
// from the parent's, and Eq. 2 leaves all three above the prune: the head then turns partly with the chest.
// Artists blend such a part only with the bone it hangs from, over the joint between them. So for a vertex whose
// largest influence is a leaf bone (no weighted bone below it in the skeleton), an influence of one of its
// ancestors two or more links up is dropped when an influence lies between them on the chain and every such
// influence is at least as large (the far one is the tail of the falloff through the near one's region), and the
// rest are renormalised. Such a part is wide: Eq. 2's distances from the leaf's and its parent's bones differ
// little across it, so the hand-over between the two is soft as well. So every leaf bone from which a tail was
// dropped somewhere is a wide end, and on the vertices it dominates whose influences all lie on its own chain,
// the weights are raised to `power` (--end-sharpness, RigRules::end_power) and renormalised (a 50/50 vertex at the
// hand-over stays 50/50, so the weights stay continuous there). Influences from other chains (a sibling, an IK foot)
// and vertices whose largest bone has bones below it are left as they were.
#pragma once
#include <vector>

#include "cpu/weights.hpp"
#include "io/gltf_io.hpp"

namespace aiw {

// `bone_joints[b]`: the skeleton joint of bone b (the bone indices of `weights`). Deterministic host arithmetic,
// the same on the CPU and the Vulkan path. Returns, per bone, how many of the vertices whose largest influence
// it is were changed (the bind report's `end_blends_vertices`).
std::vector<size_t> blend_two_at_chain_ends(std::vector<VertexWeights>& weights, const Skin& skeleton,
                                            const std::vector<int>& bone_joints, double power);

}  // namespace aiw
