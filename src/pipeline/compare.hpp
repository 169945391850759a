// Scores one weight set against another on the same mesh (docs/method.md, "How good is good"):
// pose the skeleton in `poses` random poses (every joint rotated about a random axis by up to
// +-max_angle degrees relative to the bind pose, fixed seed), skin the bind mesh with both weight sets,
// and report the RMS vertex distance over the bounding-box diagonal (mean over poses), its 99th
// percentile, the mean weight difference 1/2 sum|w - w*| a vertex, the share of vertices whose
// largest-weight joint agrees, and where the error sits: its share by the reference's dominant joint.
//
// Vertices whose reference (a) weights are unusable as stored (NaN, negative, all zero, a joint outside the
// skin: SkinnedPrimitive::original_valid) are not scored; how many is in skipped_reference_vertices. Where the
// reference's weights are usable but the candidate's are not, the comparison fails naming the vertex.
#pragma once
#include <nlohmann/json.hpp>

#include "io/gltf_io.hpp"

namespace aiw {

struct CompareOptions {
  int poses = 20;
  double max_angle_degrees = 35.0;
  unsigned seed = 1;
};

// The deformation error of the vertices whose largest reference weight is one joint's.
struct JointError {
  int skin = -1, joint = -1;
  std::string name;
  size_t vertices = 0;
  double error_share = 0;  // of the squared deformation error, summed over poses and vertices
  double rms = 0;          // RMS over these vertices and the poses, over the bounding-box diagonal
};

struct CompareResult {
  size_t vertices = 0;           // vertices scored
  double deformation_rms = 0;    // mean over poses of RMS distance / bbox diagonal
  double deformation_p99 = 0;    // mean over poses of the 99th percentile distance / bbox diagonal
  double weight_difference = 0;  // mean over vertices of 1/2 sum |wa - wb|
  double dominant_agreement = 0;
  size_t skipped_reference_vertices = 0;       // vertices not scored: the reference's stored weights are unusable
  std::vector<JointError> by_reference_joint;  // where the error sits, largest share first
  nlohmann::json to_json() const;
};

// Uses each document's original influences and a's skeleton. Throws aiw::Error(Input) when the two
// documents do not hold the same skinned primitives with the same vertex counts.
CompareResult compare_weights(const GltfDocument& a, const GltfDocument& b, const CompareOptions& options);

}  // namespace aiw
