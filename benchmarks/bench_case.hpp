// One benchmark case of aiw_bench: a model (with or without anatomy) bound at one resolution on one
// path (the CPU reference or the Vulkan device), timed stage by stage over several runs after a
// warm-up, plus linear blend skinning of the bound mesh, peak host and device memory, and the
// distance stage's work counters. The result is one JSON row (format in benchmarks/README.md).
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "io/anatomy_manifest.hpp"
#include "io/gltf_io.hpp"
#include "rig/bones.hpp"

namespace aiw {
class VulkanContext;
}

namespace aiw::bench {

struct CaseSpec {
  std::string name;  // shown in the tables: the file's stem
  const GltfDocument* doc = nullptr;
  const Anatomy* anatomy = nullptr;  // AIW when set, GVB otherwise
  int resolution = 256;
  VulkanContext* gpu = nullptr;  // nullptr: the CPU reference path
  int runs = 3;                  // timed runs after one warm-up
  int threads = 0;               // CPU threads (0: one per core)
  int candidates = 0;  // BindOptions::candidates (0: every bone's field; K: the K nearest; kCandidatesAuto: auto)
  JointRules joints;   // --include-joints / --exclude-joints of aiw bind
};

// The stages every row reports, in order (bind stages, then "LBS").
const std::vector<std::string>& stage_names();

// The distance stage's modelled memory traffic on the device per (brick, bone) visit: what the relax
// and mark kernels must read and write without cache reuse (shaders/anatomic_distance_relax.comp,
// anatomic_distance_mark.comp): each reads the list entry, the brick's 27-entry neighbour table (108 B), its
// 6^3 halo of distances (864 B) and a cost triple (16 B), and exchanges a visit flag and a list entry;
// plus 4 B per lowered voxel written. Mixed-class bricks' per-voxel classes are not counted.
constexpr double kModelBytesPerVisit = 2000.0;
constexpr double kModelBytesPerUpdate = 4.0;

// Runs the case; `say` gets one line per run (progress). A Vulkan-path case whose grid does not fit
// the device (or that the device fails) returns {"skipped": reason} with the identifying fields;
// any other aiw::Error propagates.
nlohmann::json run_case(const CaseSpec& spec, const std::function<void(const std::string&)>& say);

}  // namespace aiw::bench
