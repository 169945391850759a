// One grid for a body split into several skins over one skeleton, for an anatomy bind.
//
// Game characters often come as head, torso, legs and feet, each its own glTF skin over the same
// joints. A fitted anatomy spans them all (a femur lies in the trousers, the pelvis in both), but
// aiw::bind voxelizes each skin on its own grid. So for an anatomy bind the primitives of every skin
// that shares the first such skin's skeleton (same joint nodes and inverse bind matrices) are bound as that skin, on
// one grid over their union, and the joint indices of the result are mapped back to each primitive's own skin. Skins
// over other skeletons are left as they are. (Issue #11 makes the bind do this for every bind; then this step has
// nothing left to merge.)
#pragma once
#include <vector>

#include "io/gltf_io.hpp"

namespace aiw {

// Whether skins a and b share one skeleton: the same joint nodes in any order, and for each node the
// same inverse bind matrix (to 1e-6 of the largest entry), so their positions are in one bind space.
bool same_skeleton(const Skin& a, const Skin& b);

struct SkinUnion {
  GltfDocument doc;   // the document with the merged primitives' skin set to `target`
  int target = -1;    // the skin they are bound as (-1: nothing was merged)
  size_t merged = 0;  // how many primitives changed skin
};

// The union for the skeleton of skin `skin` (any of the group). No copy of the model is made when
// there is nothing to merge: `merged` is 0 and `doc` is left empty; bind the original then.
SkinUnion union_skins(const GltfDocument& doc, int skin);

// Maps the joint indices of a bind of `u.doc` back to each primitive's skin in `original`.
void remap_to_own_skins(const GltfDocument& original, const SkinUnion& u, std::vector<PrimitiveInfluences>& influences);

}  // namespace aiw
