// The whole bind on the CPU reference path: glTF skin (+ optional anatomy) -> voxels -> anatomic distance
// per bone (Eq. 1) -> weights (Eq. 2) -> new influences per primitive, plus a machine-readable report.
//
// The skins over one skeleton are bound together (pipeline/skin_groups.hpp): the primitives they deform
// are voxelized together on one grid, vertices with identical positions (seams, unwelded soups such as
// Fox) are welded so that they read the same voxel and get identical weights, and the result is scattered
// back to the input's vertex order, each primitive with its own skin's joint indices. Joints with an anatomy bone (AIW)
// take that bone mesh's voxels as sources; every other weighted joint takes the voxels its GVB segments cross.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "cpu/weights.hpp"
#include "io/anatomy_manifest.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/candidates_choice.hpp"
#include "rig/bones.hpp"

namespace aiw {

class VulkanContext;

struct BindOptions {
  int resolution = 256;  // voxels along the longest axis of a skin's bounding box
  int neighbors = 26;    // 26 or 6
  WeightOptions weights;
  JointRules joints;
  int threads = 0;               // 0: one per hardware thread
  VulkanContext* gpu = nullptr;  // the Vulkan device for the heavy stages; nullptr: the CPU reference
  bool verify = false;           // with gpu: also run the CPU reference and fail on any difference
  // kCandidatesAuto (pipeline/candidates_choice.hpp: heat weights K = 4 from 16 bones, Eq. 2 K = 8 from 56), 0: every
  // bone's field, K >= max_influences: the K nearest bones per voxel
  int candidates = kCandidatesAuto;
  bool auto_path = false;  // --device auto: with gpu, take the faster path (pipeline/path_choice.hpp)
};

struct BindResult {
  std::vector<PrimitiveInfluences> influences;  // same order as GltfDocument::primitives
  nlohmann::json report;                        // grid, voxel counts, bones, timings, warnings
  std::vector<std::string> warnings;
  bool on_device = false;  // the stages ran on options.gpu (false: the CPU reference)
};

// Throws aiw::Error (Input for inconsistent anatomy, Bind when no bone reaches the skin, Usage for bad options).
BindResult bind(const GltfDocument& doc, const Anatomy* anatomy, const BindOptions& options, Progress& progress);

// The device check bind() makes for each group of skins before any work, on its own (a service refuses a job
// that cannot fit before queueing it): Error(Device) saying what the grid needs and the largest
// resolution that fits. Does nothing when options.gpu is null.
void check_bind_fits_device(const GltfDocument& doc, const BindOptions& options);

}  // namespace aiw
