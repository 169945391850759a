#include "anatomy/fit_landmarks.hpp"

#include <cmath>

namespace aiw {
namespace {

struct Ctx {
  const TemplateSkeleton& t;
  const Skin& skin;
  const Humanoid& h;
  const std::vector<glm::dvec3>& joints;
  const std::vector<glm::vec3>& verts;
  std::vector<int> nearest;  // per skin vertex: its nearest joint
};

bool descends(const Skin& skin, int j, int ancestor) {
  for (int a = j; a >= 0; a = skin.joints[size_t(a)].parent)
    if (a == ancestor) return true;
  return false;
}

void from_role(const Ctx& c, Landmarks& L, const std::string& landmark, const std::string& role) {
  const int j = c.h.role_joint(role);
  if (j >= 0 && !L.count(landmark)) L[landmark] = {c.joints[size_t(j)], "joint " + c.skin.joints[size_t(j)].name};
}

// The skin vertex, among those whose nearest joint is `joint` or below it, farthest along `dir` from `from`.
bool skin_extent(const Ctx& c, int joint, const glm::dvec3& from, const glm::dvec3& dir, glm::dvec3& out) {
  double best = 0;
  bool found = false;
  for (size_t v = 0; v < c.verts.size(); ++v) {
    if (!descends(c.skin, c.nearest[v], joint)) continue;
    const double d = glm::dot(glm::dvec3(c.verts[v]) - from, dir);
    if (d > best) best = d, out = glm::dvec3(c.verts[v]), found = true;
  }
  return found;
}

// A rig without a hand joint: the wrist from the skin. The forearm's skin reaches as far as the
// fingertips when the mesh has hands (longer than 1.4 template forearms, scaled by the upper arm), then
// the wrist lies at the template's forearm share of that reach; else the reach ends at the wrist.
void wrist_from_skin(const Ctx& c, Landmarks& L, const std::string& s) {
  const int forearm = c.h.role_joint("forearm" + s);
  if (L.count("wrist" + s) || forearm < 0 || !L.count("gh" + s) || !L.count("elbow" + s)) return;
  const glm::dvec3 e = L["elbow" + s].p, dir = glm::normalize(e - L["gh" + s].p);
  glm::dvec3 far;
  if (!skin_extent(c, forearm, e, dir, far)) return;
  const double reach = glm::dot(far - e, dir);
  const double ua = glm::length(e - L["gh" + s].p) / glm::length(c.t.joint("elbow" + s) - c.t.joint("gh" + s));
  const double fa_t = glm::length(c.t.joint("wrist" + s) - c.t.joint("elbow" + s));
  const double hand_t = glm::length(c.t.joint("hand_tip" + s) - c.t.joint("wrist" + s));
  if (reach > 1.4 * fa_t * ua) {
    L["wrist" + s] = {e + dir * (reach * fa_t / (fa_t + hand_t)), "skin extent (template proportion)"};
    L["hand_tip" + s] = {e + dir * reach, "skin extent"};
  } else {
    L["wrist" + s] = {e + dir * reach, "skin extent"};
  }
}

void tips(const Ctx& c, Landmarks& L, const std::string& s) {
  wrist_from_skin(c, L, s);
  const int hand = c.h.role_joint("hand" + s);
  if (!L.count("hand_tip" + s) && hand >= 0 && L.count("elbow" + s) && L.count("wrist" + s)) {
    const glm::dvec3 w = L["wrist" + s].p, dir = glm::normalize(w - L["elbow" + s].p);
    glm::dvec3 far;
    if (skin_extent(c, hand, w, dir, far)) L["hand_tip" + s] = {w + dir * glm::dot(far - w, dir), "skin extent"};
  }
  const int foot = c.h.role_joint("foot" + s);
  if (!L.count("toe_tip" + s) && foot >= 0 && L.count("ankle" + s)) {
    glm::dvec3 far;
    if (skin_extent(c, foot, L["ankle" + s].p, c.h.anterior, far)) L["toe_tip" + s] = {far, "skin extent"};
  }
}

}  // namespace

Landmarks character_landmarks(const TemplateSkeleton& t, const Skin& skin, const Humanoid& h,
                              const std::vector<glm::dvec3>& joints, const std::vector<glm::vec3>& verts) {
  Ctx c{t, skin, h, joints, verts, std::vector<int>(verts.size(), -1)};
  for (size_t v = 0; v < verts.size(); ++v) {
    double best = INFINITY;
    for (size_t j = 0; j < joints.size(); ++j)
      if (const double d = glm::length(glm::dvec3(verts[v]) - joints[j]); d < best) best = d, c.nearest[v] = int(j);
  }
  Landmarks L;
  for (const char* side : {"_r", "_l"}) {
    const std::string s = side;
    from_role(c, L, "hip" + s, "thigh" + s);
    from_role(c, L, "knee" + s, "shank" + s);
    from_role(c, L, "ankle" + s, "foot" + s);
    from_role(c, L, "toe" + s, "toes" + s);
    from_role(c, L, "toe_tip" + s, "toe_end" + s);
    from_role(c, L, "gh" + s, "upper_arm" + s);
    from_role(c, L, "elbow" + s, "forearm" + s);
    from_role(c, L, "wrist" + s, "hand" + s);
    from_role(c, L, "wrist" + s, "wrist_end" + s);
    from_role(c, L, "hand_tip" + s, "hand_end" + s);
    tips(c, L, s);
  }
  from_role(c, L, "neck_base", "neck");
  from_role(c, L, "head", "head");
  from_role(c, L, "head_top", "head_end");
  from_role(c, L, "t12", "spine_t12");
  from_role(c, L, "t1", "spine_t1");
  if (L.count("hip_r") && L.count("hip_l"))
    L["hip_mid"] = {0.5 * (L["hip_r"].p + L["hip_l"].p), "midpoint of the hips"};
  if (!L.count("neck_base") && L.count("head") && L.count("hip_mid")) {
    const double scale = glm::length(L["head"].p - L["hip_mid"].p) / glm::length(t.joint("head") - t.joint("hip_mid"));
    L["neck_base"] = {L["head"].p - h.up * glm::length(t.joint("head") - t.joint("neck_base")) * scale, "derived"};
  }
  if (!L.count("head_top") && L.count("head") && L.count("neck_base") && L.count("hip_mid")) {
    const double scale =
        glm::length(L["neck_base"].p - L["hip_mid"].p) / glm::length(t.joint("neck_base") - t.joint("hip_mid"));
    L["head_top"] = {L["head"].p + h.up * glm::length(t.joint("head_top") - t.joint("head")) * scale, "derived"};
  }
  return L;
}

}  // namespace aiw
