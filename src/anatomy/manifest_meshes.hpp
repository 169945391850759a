// The meshes of an anatomy manifest without a glTF: for tools that need the bone and muscle meshes
// but no skin yet (aiw wrap, the shoulder example builder). The manifest is read by load_anatomy
// itself (same checks, keep clips, units and transform) against a stand-in glTF document whose one
// skin has exactly the joints the manifest names, so the meshes come out in the skin frame and units
// the manifest describes.
#pragma once
#include <glm/glm.hpp>
#include <string>

#include "io/anatomy_manifest.hpp"

namespace aiw {

struct ManifestMeshes {
  Anatomy anatomy;            // bones (with joint names) and muscles, meshes in the skin frame and units
  glm::dmat4 obj_to_skin{1};  // transform * (units / skin_units): maps an OBJ in the manifest's units into that frame
  double skin_metres_per_unit = 1.0;
};

// Throws aiw::Error(Input) as load_anatomy does, and for entries that use "gltf_nodes" (which need the
// glTF the manifest belongs to).
ManifestMeshes load_manifest_meshes(const std::string& manifest_path);

}  // namespace aiw
