// The character an anatomy is fitted into: its main skeleton (the skin whose primitives have the most
// triangles, with every other skin the bind binds together with it on one grid: the skins over joints of
// one skeleton with agreeing bind frames, pipeline/skin_groups.hpp, as a body split into head, torso,
// legs and feet usually is), the union of those primitives (bind space), the joints' bind positions, and
// the skin voxelized on the bind's grid.
#pragma once
#include <string>
#include <vector>

#include "core/grid.hpp"
#include "core/mesh.hpp"
#include "io/gltf_io.hpp"
#include "rig/bind_pose.hpp"

namespace aiw {

struct Character {
  int skin = -1;           // the main skin (index into doc.skins)
  std::vector<int> skins;  // it and every skin bound with it (its skin group), ascending
  TriMesh mesh;            // every primitive of those skins, merged (not welded), bind space
  BindPose pose;           // the main skin's joints (placeholder inverse bind matrices repaired)
  std::vector<std::string> warnings;
};

// Throws Error(Input) when the document has no skinned triangles.
Character character_of(const GltfDocument& doc);

// The skins aiw::bind binds on one grid with skin `skin` (its group, pipeline/skin_groups.hpp), ascending.
std::vector<int> skins_bound_with(const GltfDocument& doc, int skin);

// The bind's grid for the character: make_grid over the bounding box of all its primitives' vertices
// (the same box aiw::bind voxelizes once those skins are bound together).
GridSpec character_grid(const Character& c, int resolution);

}  // namespace aiw
