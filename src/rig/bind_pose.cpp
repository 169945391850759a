// Bind positions of joints, with placeholder inverse bind matrices detected and repaired.
#include "rig/bind_pose.hpp"

#include <cmath>

namespace aiw {

static glm::dvec3 origin_of(const glm::dmat4& m) { return glm::dvec3(m[3]); }

bool placeholder_inverse_bind(const glm::dmat4& m, double tol) {
  if (glm::length(origin_of(glm::inverse(m))) <= tol) return true;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r)
      if (c != r && m[c][r] != 0.0) return false;
  return true;
}

BindPose joint_bind_positions(const Skin& skin, double scale, std::vector<std::string>& warnings,
                              bool placeholders_only) {
  const size_t n = skin.joints.size();
  BindPose out;
  out.position.resize(n);
  out.bind_world.resize(n);
  std::vector<glm::dmat4> rest_to_bind(n);
  for (size_t j = 0; j < n; ++j) {
    const glm::dmat4 bind_world = glm::inverse(skin.joints[j].inverse_bind);
    out.position[j] = origin_of(bind_world);
    out.bind_world[j] = bind_world;
    rest_to_bind[j] = bind_world * glm::inverse(skin.joints[j].rest_world);
  }
  if (n < 3) return out;  // too few joints to tell a placeholder from a pose
  const double tol = 0.01 * scale;
  auto predicts = [&](size_t m, size_t j) {
    const glm::dvec3 p = glm::dvec3(rest_to_bind[m] * skin.joints[j].rest_world * glm::dvec4(0, 0, 0, 1));
    return p;
  };
  size_t best = 0, best_agree = 0;
  for (size_t m = 0; m < n; ++m) {
    size_t agree = 0;
    for (size_t j = 0; j < n; ++j)
      if (glm::length(predicts(m, j) - out.position[j]) <= tol) ++agree;
    if (agree > best_agree) best_agree = agree, best = m;
  }
  if (2 * best_agree <= n) {
    warnings.push_back("skin '" + skin.name +
                       "': the rest pose differs from the bind pose; joint positions are taken "
                       "from the inverse bind matrices as they are");
    return out;
  }
  std::string names;
  for (size_t j = 0; j < n; ++j) {
    const glm::dvec3 p = predicts(best, j);
    const bool placeholder = !placeholders_only || placeholder_inverse_bind(skin.joints[j].inverse_bind, tol);
    if (glm::length(p - out.position[j]) > tol && placeholder) {
      out.position[j] = p;
      out.bind_world[j] = rest_to_bind[best] * skin.joints[j].rest_world;
      out.repaired.push_back(int(j));
      if (out.repaired.size() <= 8) names += (out.repaired.size() > 1 ? ", " : "") + skin.joints[j].name;
    }
  }
  if (!out.repaired.empty())
    warnings.push_back("skin '" + skin.name + "': " + std::to_string(out.repaired.size()) +
                       " joints have inverse bind matrices that contradict the rest pose (" + names +
                       (out.repaired.size() > 8 ? ", ..." : "") + "); their rest-pose positions are used");
  return out;
}

}  // namespace aiw
