#include "anatomy/arm_raise_measures.hpp"

#include <algorithm>
#include <cmath>

#include "anatomy/fit_character.hpp"
#include "anatomy/mesh_measure.hpp"
#include "anatomy/mesh_query.hpp"
#include "cpu/lbs.hpp"

namespace aiw {
namespace {

struct Posed {
  TriMesh bind;          // as stored (where the regions are chosen, against the fitted anatomy)
  TriMesh rest, raised;  // skinned in the file's rest pose and raised, mapped back by the skin's bind -> world map
};

// Every primitive of the skeleton's skins, skinned with the file's weights at rest and raised.
Posed pose_skins(const GltfDocument& doc, int skin, const ArmRaise& raise) {
  const std::vector<glm::dmat4> rest_world = pose_world_matrices(doc, rest_pose(doc));
  const std::vector<glm::dmat4> raised_world = pose_world_matrices(doc, raise.pose(doc));
  const SkinJoint& j0 = doc.skins[size_t(skin)].joints[0];
  const glm::dmat4 world_to_bind = glm::inverse(j0.rest_world * j0.inverse_bind);
  const std::vector<int> skins = skins_bound_with(doc, skin);
  Posed out;
  for (const auto& p : doc.primitives) {
    if (std::find(skins.begin(), skins.end(), p.skin) == skins.end()) continue;
    TriMesh bind, rest, raised;
    bind.positions = p.positions;
    bind.triangles = rest.triangles = raised.triangles = p.triangles;
    rest.positions =
        skin_positions(p.positions, p.original_joints, p.original_weights, skin_matrices(doc, p.skin, rest_world));
    raised.positions =
        skin_positions(p.positions, p.original_joints, p.original_weights, skin_matrices(doc, p.skin, raised_world));
    for (auto& v : rest.positions) v = glm::vec3(world_to_bind * glm::dvec4(glm::dvec3(v), 1.0));
    for (auto& v : raised.positions) v = glm::vec3(world_to_bind * glm::dvec4(glm::dvec3(v), 1.0));
    out.bind.append(bind);
    out.rest.append(rest);
    out.raised.append(raised);
  }
  return out;
}

}  // namespace

nlohmann::json ArmRaiseMeasures::to_json() const {
  return {{"file", file},
          {"height", height},
          {"thorax_vertices", thorax_vertices},
          {"thorax_drag_rms", thorax_drag_rms},
          {"thorax_drag_rms_per_height", thorax_drag_rms / height},
          {"volume_ratio", volume_ratio},
          {"shoulder_top_vertices", cap_vertices},
          {"shoulder_top_distance_change", cap_distance_change},
          {"shoulder_top_distance_change_per_height", cap_distance_change / height}};
}

ArmRaiseMeasures measure_arm_raise(const GltfDocument& doc, const Anatomy& anatomy, const Humanoid& h,
                                   const ArmRaise& raise, int skin) {
  ArmRaiseMeasures m;
  m.file = doc.path;
  const Posed P = pose_skins(doc, skin, raise);
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& v : P.bind.positions)
    lo = std::min(lo, glm::dot(glm::dvec3(v), h.up)), hi = std::max(hi, glm::dot(glm::dvec3(v), h.up));
  m.height = hi - lo;
  m.volume_ratio = signed_volume(P.raised) / signed_volume(P.rest);
  // Chest: nearest fitted bone is a thorax bone.
  std::vector<TriangleBvh> bones;
  std::vector<bool> thorax;
  for (const auto& b : anatomy.bones) bones.emplace_back(b.mesh), thorax.push_back(b.name.rfind("Thorax", 0) == 0);
  double drag2 = 0;
  for (size_t v = 0; v < P.bind.positions.size(); ++v) {
    const glm::dvec3 x(P.bind.positions[v]);
    double best = INFINITY;
    int nearest = -1;
    for (size_t b = 0; b < bones.size(); ++b) {
      const auto hit = bones[b].nearest(x, best);
      if (hit.triangle >= 0 && hit.distance < best) best = hit.distance, nearest = int(b);
    }
    if (nearest < 0 || !thorax[size_t(nearest)]) continue;
    ++m.thorax_vertices;
    const glm::dvec3 d = glm::dvec3(P.raised.positions[v]) - glm::dvec3(P.rest.positions[v]);
    drag2 += glm::dot(d, d);
  }
  if (m.thorax_vertices) m.thorax_drag_rms = std::sqrt(drag2 / double(m.thorax_vertices));
  // Top of each raised shoulder.
  const Skin& s = doc.skins[size_t(skin)];
  const std::vector<glm::dmat4> rest_world = pose_world_matrices(doc, rest_pose(doc));
  const std::vector<glm::dmat4> raised_world = pose_world_matrices(doc, raise.pose(doc));
  const glm::dmat4 world_to_bind = glm::inverse(s.joints[0].rest_world * s.joints[0].inverse_bind);
  const double radius = m.height * 60.0 / 1708.0;
  double change = 0;
  for (const char* side : {"_r", "_l"}) {
    const int ua = h.role_joint(std::string("upper_arm") + side);
    bool raised = false;
    for (const auto& j : raise.joints) raised = raised || (ua >= 0 && j.node == s.joints[size_t(ua)].node);
    if (!raised) continue;
    const int node = s.joints[size_t(ua)].node;
    const glm::dvec3 gh = glm::dvec3(glm::inverse(s.joints[size_t(ua)].inverse_bind)[3]);
    const glm::dvec3 gh_rest = glm::dvec3(world_to_bind * rest_world[size_t(node)][3]);
    const glm::dvec3 gh_raised = glm::dvec3(world_to_bind * raised_world[size_t(node)][3]);
    for (size_t v = 0; v < P.bind.positions.size(); ++v) {
      const glm::dvec3 x(P.bind.positions[v]);
      if (glm::dot(x - gh, h.up) <= 0 || glm::length(x - gh) > radius) continue;
      ++m.cap_vertices;
      change += glm::length(glm::dvec3(P.raised.positions[v]) - gh_raised) -
                glm::length(glm::dvec3(P.rest.positions[v]) - gh_rest);
    }
  }
  if (m.cap_vertices) m.cap_distance_change = change / double(m.cap_vertices);
  return m;
}

}  // namespace aiw
