#include "rig/bone_axis.hpp"

#include <cmath>

namespace aiw {

std::string BoneAxis::name() const {
  if (!found) return "none";
  return std::string(sign > 0 ? "+" : "-") + "XYZ"[axis];
}

glm::dvec3 BoneAxis::direction(const glm::dmat4& bind_world) const {
  const glm::dvec3 a(bind_world[axis]);
  const double len = glm::length(a);
  return len > 0 ? a * (double(sign) / len) : a;
}

BoneAxis detect_bone_axis(const std::vector<glm::dmat4>& bind_world,
                          const std::vector<std::vector<glm::dvec3>>& children) {
  constexpr double kAgree = 0.95;
  int votes[3][2] = {{0, 0}, {0, 0}, {0, 0}};  // [axis][sign < 0]
  BoneAxis out;
  for (size_t j = 0; j < bind_world.size(); ++j) {
    if (children[j].size() != 1) continue;
    const glm::dvec3 origin(bind_world[j][3]);
    const glm::dvec3 d = children[j][0] - origin;
    if (!(glm::length(d) > 0)) continue;
    ++out.joints;
    for (int a = 0; a < 3; ++a) {
      const glm::dvec3 axis(bind_world[j][a]);
      if (!(glm::length(axis) > 0)) continue;
      const double c = glm::dot(glm::normalize(axis), glm::normalize(d));
      if (std::abs(c) > kAgree) ++votes[a][c < 0];
    }
  }
  int best = 0;
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s)
      if (votes[a][s] > best) best = votes[a][s], out.axis = a, out.sign = s ? -1 : 1;
  out.agreeing = best;
  out.found = out.joints >= 3 && 10 * best >= 9 * out.joints;
  return out;
}

}  // namespace aiw
