// Skins bound together (issue #11, "Outfits and accessories in their own skin"). A character's visor, helmet,
// hair or armour is often its own mesh with its own glTF skin over the same skeleton, and contains no joint:
// bound on its own grid no joint would reach it. So every skin whose joints are nodes of one skeleton is bound
// on one grid over the union of their triangles: an accessory's voxels touch the body and are reached through
// it, or form an island that reads the nearest reached voxel.
//
// Two skins join a group when they share a joint node and agree on the bind frame of every shared node (their
// bind spaces are then one space). The group's skeleton is the union of the skins' joints (in the order of
// first appearance; parents are the nearest ancestor nodes among them). Each skin keeps its own joints array:
// a vertex of a skin can only take weight from that skin's joints, and the result is written with that skin's
// indices. Skins that share no node, or whose bind frames disagree, are bound on their own.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/gltf_io.hpp"

namespace aiw {

struct SkinGroup {
  std::vector<int> skins;               // indices into GltfDocument::skins, ascending
  Skin skeleton;                        // the union of their joints (index: "group joint")
  std::vector<std::vector<int>> local;  // per entry of `skins`: group joint -> that skin's joint index, or -1
  std::vector<int> joint_set;           // per entry of `skins`: skins with the same set of joint nodes share it
  int joint_sets = 1;                   // how many different sets
  // The label for messages: "skin 3", "skin 0 'Body'", "skins 0, 1, 2, 3".
  std::string label(const GltfDocument& doc) const;
  // Index of skin `skin` in `skins` (-1 when not in the group).
  int position_of(int skin) const;
  // The group joint of joint `joint` of skin `skin` (-1 when the skin is not in the group).
  int group_joint(int skin, int joint) const;
};

// Groups the skins that some skinned primitive uses. `scale` is a length of the model (its bounding-box
// diagonal): bind frames agree when their origins lie within 1e-4 of it and their axes within 1e-4.
std::vector<SkinGroup> group_skins(const GltfDocument& doc, double scale);
// The same with `scale` the bounding-box diagonal of every skinned primitive (what a bind uses).
std::vector<SkinGroup> group_skins(const GltfDocument& doc);

// A vertex may only take weight from its own skin's joints: where the group's skins list different joints, sets
// the sampled distances (row-major vertices x bones, as SolveOutput::sampled) of every bone whose group joint
// (`bone_joint`) is not in the vertex's joint set (`vertex_joint_set`, per vertex) to kUnreached.
// [joint set][bone]: whether the bone's group joint (`bone_joint`) is one of that joint set's; empty when the
// group has one joint set (every bone may weight every vertex).
std::vector<std::vector<char>> allowed_bones(const SkinGroup& group, const std::vector<int>& bone_joint);
void mask_foreign_bones(const SkinGroup& group, const std::vector<int>& vertex_joint_set,
                        const std::vector<int>& bone_joint, std::vector<uint32_t>& sampled);

}  // namespace aiw
