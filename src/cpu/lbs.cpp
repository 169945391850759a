#include "cpu/lbs.hpp"

namespace aiw {

std::vector<glm::vec3> skin_positions(const std::vector<glm::vec3>& rest,
                                      const std::vector<std::array<uint16_t, 8>>& joints,
                                      const std::vector<std::array<float, 8>>& weights,
                                      const std::vector<glm::dmat4>& skin_matrix) {
  std::vector<glm::vec3> out(rest.size());
  for (size_t v = 0; v < rest.size(); ++v) {
    glm::dvec4 p(0.0);
    const glm::dvec4 r(glm::dvec3(rest[v]), 1.0);
    for (int i = 0; i < 8; ++i)
      if (weights[v][i] != 0.0f) p += double(weights[v][i]) * (skin_matrix[joints[v][i]] * r);
    out[v] = glm::vec3(p);
  }
  return out;
}

}  // namespace aiw
