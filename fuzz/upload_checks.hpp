// What the fuzz targets run on one input, shared with the regression tests (tests/test_fuzz_regressions.cpp)
// so that a saved input is replayed through exactly the code that found it. Header-only: the fuzz build
// (clang, sanitizers) and the normal build (the test suite) each compile it against their own aiw library.
//
// check_gltf_upload: what the service does with an uploaded glTF before the heavy bind
// (src/service/job_runner.cpp check_submission, src/pipeline/bind.cpp): load_gltf_bytes; for every group of
// skins over one skeleton (pipeline/skin_groups.hpp), the "weld vertices" stage (merge, check the mesh, make
// the grid) and the skeleton's bind positions and bone segments by the rig rules (the voxel-free part of
// skin_bones: the grid's box stands for the skin); then the bound .glb written back
// (encode_glb, one placeholder influence per vertex) and read again, as the page's comparison does.
//
// check_anatomy_upload: load_anatomy_files against a fixed glTF, the bundled example
// examples/shoulder/shoulder.glb (joints thorax, clavicle, scapula, humerus, forearm). The input is the
// manifest's JSON text, then each mesh as a line "@@@ PATH" followed by its OBJ text.
//
// Both throw aiw::Error for an input they refuse; anything else (Error(Internal), another exception, a
// crash, a sanitizer report) is a bug.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "fuzz_backend.hpp"
#include "io/anatomy_manifest.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/bind_stages.hpp"
#include "pipeline/skin_groups.hpp"
#include "rig/bind_pose.hpp"
#include "rig/bones.hpp"

namespace aiw::fuzz {

constexpr int kFuzzResolution = 32;  // small: the grid is made, never filled

inline void check_skeleton(const SkinGroup& group, const WeldedSkin& welded) {
  std::vector<std::string> warnings;
  const double diag = glm::length(welded.mesh.bbox_max() - welded.mesh.bbox_min());
  const BindPose pose = joint_bind_positions(group.skeleton, diag, warnings);
  const GridSpec grid = welded.grid;
  SkinQuery q;
  q.inside = [grid](const glm::dvec3& p) { return grid.contains(grid.voxel_of(p)); };
  q.crosses = [inside = q.inside](const std::vector<Segment>& segments) {
    return std::any_of(segments.begin(), segments.end(), [&](const Segment& s) { return inside(s.a) || inside(s.b); });
  };
  q.nearest = [grid](const glm::dvec3& p, double max_distance, glm::dvec3& centre) {
    const glm::dvec3 c = glm::clamp(p, grid.center(glm::ivec3(0)), grid.center(grid.dims - 1));
    if (!(glm::length(c - p) <= max_distance)) return false;
    centre = c;
    return true;
  };
  q.voxel = grid.width;
  q.step = grid.width / 4;
  q.max_length = glm::length(glm::dvec3(grid.dims)) * grid.width;
  build_bones(group.skeleton, pose, JointRules{}, q);
}

inline void check_write_back(const GltfDocument& doc) {
  std::vector<PrimitiveInfluences> influences(doc.primitives.size());
  for (size_t p = 0; p < doc.primitives.size(); ++p) {
    const size_t n = doc.primitives[p].positions.size();
    influences[p].joints.assign(n, {});
    influences[p].weights.assign(n, {});
    for (auto& w : influences[p].weights) w[0] = 1.0f;
  }
  load_gltf_bytes(encode_glb(doc, influences), "the result");
}

inline void check_gltf_upload(const std::string& bytes) {
  const GltfDocument doc = load_gltf_bytes(bytes, "upload.glb");
  FuzzBackend backend;
  for (const SkinGroup& group : group_skins(doc)) {
    const WeldedSkin welded = weld_skin(doc, group, kFuzzResolution, backend, group.label(doc));
    check_skeleton(group, welded);
  }
  check_write_back(doc);
}

inline const GltfDocument& anatomy_fixed_document() {
  static const GltfDocument doc = load_gltf(AIW_SOURCE_DIR "/examples/shoulder/shoulder.glb");
  return doc;
}

// Splits an input at lines "@@@ PATH" into the manifest and its meshes.
inline AnatomyFiles split_anatomy_input(const std::string& input) {
  const std::string marker = "@@@ ";
  AnatomyFiles files;
  std::string* current = &files.manifest;
  size_t pos = 0;
  while (pos < input.size()) {
    size_t end = input.find('\n', pos);
    if (end == std::string::npos) end = input.size();
    const std::string line = input.substr(pos, end - pos);
    if (line.compare(0, marker.size(), marker) == 0) {
      current = &files.meshes[line.substr(marker.size())];
      current->clear();
    } else {
      current->append(line).append("\n");
    }
    pos = end + 1;
  }
  return files;
}

inline Anatomy check_anatomy_upload(const std::string& input) {
  return load_anatomy_files(split_anatomy_input(input), "anatomy.json", anatomy_fixed_document());
}

}  // namespace aiw::fuzz
