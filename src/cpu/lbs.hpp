// Linear blend skinning on the CPU (docs/method.md, "LBS"):  v' = sum_i w_i * M_i * B_i^-1 * v,
// with skin_matrix[j] = M_j * B_j^-1 (the joint's posed world matrix times its inverse bind matrix).
//
// skin_positions_normals is the CPU twin of gpu/lbs_gpu.hpp (same contract). Positions:
// v' = sum_i w_i * S_i * v with S_i = M_i * B_i^-1. Normals: with A = sum_i w_i * S_i(3x3) the blended linear part, n'
// = normalize(cof(A) n), cof(A) = det(A) * A^-T the cofactor matrix, i.e. the inverse-transpose of the blended matrix
// up to a positive/negative scale that normalize removes (up to sign when det(A) < 0, which keeps n' pointing out of
// the surface whose orientation A flips). A normal whose image is (numerically) zero stays (0,0,0). Inputs:
// joints/weights have one row per vertex, a weight of 0 ignores its joint; normals may be empty (then the output
// normals are empty). Sizes: out = rest.size().
#pragma once
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "core/shared_constants.h"

namespace aiw {

// Posed positions of `rest` under up to kMaxInfluences (8) influences per vertex; joints index skin_matrix.
std::vector<glm::vec3> skin_positions(const std::vector<glm::vec3>& rest,
                                      const std::vector<std::array<uint16_t, kMaxInfluences>>& joints,
                                      const std::vector<std::array<float, kMaxInfluences>>& weights,
                                      const std::vector<glm::dmat4>& skin_matrix);

struct SkinnedPositionsNormals {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
};

SkinnedPositionsNormals skin_positions_normals(const std::vector<glm::vec3>& rest,
                                               const std::vector<glm::vec3>& rest_normals,
                                               const std::vector<std::array<uint16_t, kMaxInfluences>>& joints,
                                               const std::vector<std::array<float, kMaxInfluences>>& weights,
                                               const std::vector<glm::dmat4>& skin_matrix);

// Area-weighted vertex normals of a triangle mesh (unit length; (0,0,0) for a vertex on no triangle).
std::vector<glm::vec3> vertex_normals(const std::vector<glm::vec3>& positions,
                                      const std::vector<glm::uvec3>& triangles);

}  // namespace aiw
