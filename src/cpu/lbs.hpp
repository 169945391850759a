// Linear blend skinning on the CPU (METHOD.md, "LBS"):  v' = sum_i w_i * M_i * B_i^-1 * v,
// with skin_matrix[j] = M_j * B_j^-1 (the joint's posed world matrix times its inverse bind matrix).
#pragma once
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace aiw {

// Posed positions of `rest` under up to 8 influences per vertex; joints index skin_matrix.
std::vector<glm::vec3> skin_positions(const std::vector<glm::vec3>& rest,
                                      const std::vector<std::array<uint16_t, 8>>& joints,
                                      const std::vector<std::array<float, 8>>& weights,
                                      const std::vector<glm::dmat4>& skin_matrix);

}  // namespace aiw
