#include "anatomy/arm_raise.hpp"

#include <cmath>

#include "core/error.hpp"

namespace aiw {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The direction `bind_dir` (bind space) in joint j's local frame at rest: bind -> world through the
// skin's bind-to-rest map, then the inverse of the joint's rest world rotation.
glm::dvec3 local_axis(const SkinJoint& j, const glm::dvec3& bind_dir) {
  const glm::dmat4 bind_to_world = j.rest_world * j.inverse_bind;
  const glm::dvec3 world = glm::dmat3(bind_to_world) * bind_dir;
  return glm::normalize(glm::inverse(glm::dmat3(j.rest_world)) * world);
}

}  // namespace

ArmRaise plan_arm_raise(const GltfDocument& doc, const Humanoid& h, int skin_index, const std::vector<glm::dvec3>& p,
                        const ArmRaiseOptions& o) {
  const Skin& skin = doc.skins[size_t(skin_index)];
  ArmRaise r;
  for (int side = 0; side < 2; ++side) {
    if ((side == 0 && o.side == "left") || (side == 1 && o.side == "right")) continue;
    const std::string s = side == 0 ? "_r" : "_l";
    const int ua = h.role_joint("upper_arm" + s), fa = h.role_joint("forearm" + s), cl = h.role_joint("clavicle" + s);
    if (ua < 0 || fa < 0)
      fail(ErrorKind::Bind, doc.path + ": no " + (side == 0 ? "right" : "left") + " upper arm and forearm to raise");
    const glm::dvec3 arm = glm::normalize(p[size_t(fa)] - p[size_t(ua)]);
    const double down = -glm::dot(arm, h.up), lateral = std::abs(glm::dot(arm, h.right));
    const double rest = std::atan2(lateral, down) * 180 / kPi;
    r.rest_elevation_deg[side] = rest;
    const double delta = std::max(0.0, o.elevation_deg - rest);
    const double sign = side == 0 ? -1.0 : 1.0;  // about anterior: the right arm rises with a negative angle
    if (cl >= 0)
      r.joints.push_back({skin.joints[size_t(cl)].node, skin.joints[size_t(cl)].name, sign * delta / 3,
                          local_axis(skin.joints[size_t(cl)], h.anterior)});
    const double at_gh = cl >= 0 ? 2 * delta / 3 : delta;
    r.joints.push_back({skin.joints[size_t(ua)].node, skin.joints[size_t(ua)].name, sign * at_gh,
                        local_axis(skin.joints[size_t(ua)], h.anterior)});
  }
  return r;
}

nlohmann::json ArmRaise::pose_file() const {
  nlohmann::json rot = nlohmann::json::object();
  for (const auto& j : joints)
    rot[j.name] = {{"axis", {j.local_axis.x, j.local_axis.y, j.local_axis.z}}, {"degrees", j.degrees}};
  return {{"aiw_pose", 1},
          {"_what",
           "arm raise (aiw anatomy raise-arm): clavicle a third, upper arm two thirds of the rotation to 150 degrees "
           "of elevation"},
          {"rotations", rot}};
}

std::vector<NodePose> ArmRaise::pose(const GltfDocument& doc, double fraction) const {
  std::vector<NodePose> nodes = rest_pose(doc);
  for (const auto& j : joints) {
    const glm::dquat q = glm::angleAxis(glm::radians(j.degrees * fraction), j.local_axis);
    NodePose& n = nodes[size_t(j.node)];
    if (n.has_matrix)
      n.matrix = n.matrix * glm::mat4_cast(q);
    else
      n.rotation = n.rotation * q;
  }
  return nodes;
}

}  // namespace aiw
