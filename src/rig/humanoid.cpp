#include "rig/humanoid.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace aiw {
namespace {

constexpr double kPi = 3.14159265358979323846;
const char* kAdvice =
    "the anatomy template is a standing human; bind this character without --anatomy (GVB), or "
    "give --map joints.json if it is a humanoid with unusual joint names (docs/anatomy-fit.md)";

int first(const RoleMap& r, const std::string& role) {
  const auto it = r.find(role);
  return it == r.end() || it->second.empty() ? -1 : it->second[0];
}
bool have(const RoleMap& r, const std::string& role) { return first(r, role) >= 0; }
bool have_any(const RoleMap& r, const std::string& base) {
  return have(r, base + "_r") || have(r, base + "_l") || have(r, base + "_?");
}

bool has_arm(const RoleMap& r) {
  for (const char* s : {"_r", "_l", "_?"})
    if (have(r, std::string("upper_arm") + s) && have(r, std::string("forearm") + s)) return true;
  return false;
}

// The torso's two ends in the character: (lower, upper) joint positions, or false.
bool torso_ends(const RoleMap& r, const std::vector<glm::dvec3>& p, glm::dvec3& lower, glm::dvec3& upper) {
  if (have(r, "thigh_r") && have(r, "thigh_l"))
    lower = 0.5 * (p[size_t(first(r, "thigh_r"))] + p[size_t(first(r, "thigh_l"))]);
  else if (have(r, "spine_t12"))
    lower = p[size_t(first(r, "spine_t12"))];
  else if (have(r, "hips"))
    lower = p[size_t(first(r, "hips"))];
  else
    return false;
  if (have(r, "neck"))
    upper = p[size_t(first(r, "neck"))];
  else if (have(r, "spine_t1"))
    upper = p[size_t(first(r, "spine_t1"))];
  else if (have(r, "head"))
    upper = p[size_t(first(r, "head"))];
  else
    return false;
  return glm::length(upper - lower) > 0;
}

bool has_core(const RoleMap& r, const std::vector<glm::dvec3>& p) {
  glm::dvec3 a, b;
  return torso_ends(r, p, a, b) && has_arm(r);
}

std::string missing_list(const RoleMap& r) {
  std::string m;
  auto need = [&](bool ok, const char* what) {
    if (!ok) m += (m.empty() ? "" : ", ") + std::string(what);
  };
  need(have(r, "hips") || (have(r, "thigh_r") && have(r, "thigh_l")) || have(r, "spine_t12"), "hips (or both thighs)");
  need(have(r, "neck") || have(r, "head") || have(r, "spine_t1"), "neck or head");
  need(have_any(r, "upper_arm"), "upper_arm_r/l");
  need(have_any(r, "forearm"), "forearm_r/l");
  return m;
}

std::string found_list(const Skin& skin, const RoleMap& r) {
  std::string f;
  for (const auto& [role, js] : r)
    for (int j : js) f += (f.empty() ? "" : ", ") + role + "=" + skin.joints[size_t(j)].name;
  return f.empty() ? "nothing" : f;
}

glm::dvec3 horizontal(const glm::dvec3& v, const glm::dvec3& up) { return v - up * glm::dot(v, up); }

// The front from the skin of the feet: each foot's vertices (nearest joint: the foot or below it) lie
// ahead of its ankle. Zero when there are no feet or they disagree.
glm::dvec3 front_from_feet(const Skin& skin, const RoleMap& r, const std::vector<glm::dvec3>& p,
                           const std::vector<glm::vec3>& verts, const glm::dvec3& up) {
  std::vector<int> owner(p.size(), -1);  // joint -> the foot it belongs to (0, 1) or -1
  int k = 0;
  for (const char* side : {"_r", "_l"}) {
    const int f = first(r, std::string("foot") + side);
    if (f >= 0)
      for (size_t j = 0; j < p.size(); ++j)
        for (int a = int(j); a >= 0; a = skin.joints[size_t(a)].parent)
          if (a == f) owner[j] = k;
    ++k;
  }
  glm::dvec3 sum[2] = {glm::dvec3(0.0), glm::dvec3(0.0)};
  for (const auto& v : verts) {
    size_t best = 0;
    double bd = INFINITY;
    for (size_t j = 0; j < p.size(); ++j)
      if (const double d = glm::length(glm::dvec3(v) - p[j]); d < bd) bd = d, best = j;
    if (owner[best] >= 0) {
      const int f = first(r, owner[best] == 0 ? "foot_r" : "foot_l");
      sum[owner[best]] += horizontal(glm::dvec3(v) - p[size_t(f)], up);
    }
  }
  glm::dvec3 dir(0.0);
  for (const auto& s : sum)
    if (glm::length(s) > 0) dir += glm::normalize(s);
  return glm::length(dir) > 0.6 ? glm::normalize(dir) : glm::dvec3(0.0);
}

void orient(const Skin& skin, Humanoid& h, const std::vector<glm::dvec3>& p, const std::vector<glm::vec3>& verts,
            bool names_have_sides) {
  const RoleMap& r = h.roles;
  glm::dvec3 toes(0.0);
  for (const char* s : {"_r", "_l"})
    if (have(r, std::string("toes") + s) && have(r, std::string("foot") + s))
      toes +=
          horizontal(p[size_t(first(r, std::string("toes") + s))] - p[size_t(first(r, std::string("foot") + s))], h.up);
  glm::dvec3 front(0.0);
  if (glm::length(toes) > 0) front = glm::normalize(toes), h.facing = "toes";
  if (glm::length(front) == 0) {
    front = front_from_feet(skin, r, p, verts, h.up);
    if (glm::length(front) > 0) h.facing = "feet";
  }
  if (glm::length(front) == 0 && names_have_sides) {
    glm::dvec3 rs(0.0), ls(0.0);
    for (const auto& [role, js] : r)
      for (int j : js) {
        if (role.size() > 2 && role.compare(role.size() - 2, 2, "_r") == 0) rs += p[size_t(j)];
        if (role.size() > 2 && role.compare(role.size() - 2, 2, "_l") == 0) ls += p[size_t(j)];
      }
    const glm::dvec3 right = horizontal(rs - ls, h.up);
    if (glm::length(right) > 0) front = glm::normalize(glm::cross(h.up, glm::normalize(right))), h.facing = "names";
  }
  if (glm::length(front) == 0) {
    const glm::dvec3 z = horizontal(glm::dvec3(0, 0, 1), h.up), y = horizontal(glm::dvec3(0, -1, 0), h.up);
    front = glm::normalize(glm::length(z) > 0.5 ? z : y);
    h.facing = "convention";
  }
  h.anterior = front;
  h.right = glm::normalize(glm::cross(h.anterior, h.up));
}

bool ends_with(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

// Sets every sided role from the geometry: per limb (arm roles, leg roles) the side whose joints lie
// on the character's right becomes _r; "_?" roles go by their own position.
void resolve_sides(Humanoid& h, const std::vector<glm::dvec3>& p, const glm::dvec3& mid) {
  const std::vector<std::string> arm = {"clavicle", "scapula", "upper_arm", "forearm",
                                        "hand",     "fingers", "hand_end",  "wrist_end"};
  const std::vector<std::string> leg = {"thigh", "shank", "foot", "toes", "toe_end"};
  RoleMap out;
  for (int li = 0; li < 2; ++li) {
    const std::vector<std::string>& limb = li == 0 ? arm : leg;
    double side_of[2] = {0, 0};
    for (const auto& base : limb)
      for (int s = 0; s < 2; ++s)
        for (int j : h.roles[base + (s == 0 ? "_r" : "_l")]) side_of[s] += glm::dot(p[size_t(j)] - mid, h.right);
    const bool swap = side_of[0] < side_of[1];
    if (swap)
      h.notes.push_back(std::string("the names' right and left ") + (li == 0 ? "arms" : "legs") +
                        " lie on the other side of the body; sides are taken from the geometry");
    for (const auto& base : limb) {
      for (int s = 0; s < 2; ++s) {
        auto& v = h.roles[base + (s == 0 ? "_r" : "_l")];
        auto& dst = out[base + ((s == 0) != swap ? "_r" : "_l")];
        dst.insert(dst.end(), v.begin(), v.end());
      }
      for (int j : h.roles[base + "_?"])
        out[base + (glm::dot(p[size_t(j)] - mid, h.right) >= 0 ? "_r" : "_l")].push_back(j);
    }
  }
  for (auto& [role, js] : h.roles)
    if (!ends_with(role, "_r") && !ends_with(role, "_l") && !ends_with(role, "_?")) out[role] = js;
  for (auto it = out.begin(); it != out.end();) it = it->second.empty() ? out.erase(it) : std::next(it);
  h.roles = out;
}

void check_standing(const Skin& skin, const Humanoid& h, const std::vector<glm::dvec3>& p) {
  for (const char* s : {"_r", "_l"}) {
    const int hip = first(h.roles, std::string("thigh") + s);
    int end = first(h.roles, std::string("foot") + s);
    if (end < 0) end = first(h.roles, std::string("shank") + s);
    if (hip < 0 || end < 0) continue;
    const glm::dvec3 leg = p[size_t(end)] - p[size_t(hip)];
    const double angle = std::acos(std::clamp(glm::dot(glm::normalize(leg), -h.up), -1.0, 1.0)) * 180 / kPi;
    if (angle > 35)
      fail(ErrorKind::Bind, "not a standing humanoid: the leg " + skin.joints[size_t(hip)].name + " -> " +
                                skin.joints[size_t(end)].name + " points " + std::to_string(int(std::lround(angle))) +
                                " degrees away from the torso's downward direction (a standing human: under 35); " +
                                kAdvice);
  }
  const int head = first(h.roles, "head"), neck = first(h.roles, "neck");
  if (head >= 0 && neck >= 0 && glm::dot(p[size_t(head)] - p[size_t(neck)], h.up) <= 0)
    fail(ErrorKind::Bind, "not a standing humanoid: the head joint " + skin.joints[size_t(head)].name +
                              " is not above the neck " + skin.joints[size_t(neck)].name + "; " + kAdvice);
}

}  // namespace

int Humanoid::role_joint(const std::string& role) const { return first(roles, role); }

Humanoid analyse_humanoid(const Skin& skin, const std::vector<glm::dvec3>& p, const std::vector<glm::vec3>& verts,
                          const RigOptions& opt) {
  Humanoid h;
  bool names_have_sides = true;
  std::string why;
  if (opt.rig == "hierarchy") {
    h.roles = hierarchy_roles(skin, p, why), h.method = "hierarchy", names_have_sides = false;
  } else if (opt.rig == "auto") {
    auto [name, r] = best_preset(skin);
    h.roles = r, h.method = "preset " + name;
    if (!has_core(r, p)) {
      RoleMap hr = hierarchy_roles(skin, p, why);
      if (has_core(hr, p))
        h.roles = hr, h.method = "hierarchy", names_have_sides = false;
      else
        why =
            (name.empty() ? "no name preset matches" : "best name preset '" + name + "' finds " + found_list(skin, r)) +
            "; hierarchy: " + (why.empty() ? "no torso and arm" : why);
    }
  } else {
    h.roles = match_preset(skin, opt.rig), h.method = "preset " + opt.rig;
  }
  if (!opt.map_file.empty()) apply_map_file(skin, opt.map_file, h.roles), h.method += " + map " + opt.map_file;
  if (!opt.map_json.empty()) apply_joint_map(skin, opt.map_json, "option map", h.roles), h.method += " + map option";
  glm::dvec3 lower, upper;
  if (!has_core(h.roles, p) || !torso_ends(h.roles, p, lower, upper))
    fail(ErrorKind::Bind, "no humanoid skeleton: could not match " + missing_list(h.roles) + " (" +
                              (why.empty() ? "found: " + found_list(skin, h.roles) : why) + "); " + kAdvice);
  h.up = glm::normalize(upper - lower);
  orient(skin, h, p, verts, names_have_sides);
  resolve_sides(h, p, lower);
  check_standing(skin, h, p);
  std::vector<bool> used(p.size(), false);
  for (const auto& [role, js] : h.roles)
    for (int j : js) used[size_t(j)] = true;
  for (size_t j = 0; j < p.size(); ++j)
    if (!used[j]) h.extras.push_back(int(j));
  return h;
}

}  // namespace aiw
