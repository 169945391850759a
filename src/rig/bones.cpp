// Joint roles and bone segments for GVB sources.
#include "rig/bones.hpp"

#include <algorithm>
#include <cctype>

namespace aiw {

const char* joint_role_name(JointRole r) {
  switch (r) {
    case JointRole::Bone: return "bone";
    case JointRole::EndMarker: return "end marker";
    case JointRole::IkTarget: return "IK target";
    case JointRole::Excluded: return "excluded";
    case JointRole::LeafOutsideSkin: return "leaf outside the skin";
  }
  return "?";
}

static std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool glob_match(const std::string& pattern, const std::string& text) {
  const std::string p = lower(pattern), t = lower(text);
  size_t pi = 0, ti = 0, star = std::string::npos, mark = 0;
  while (ti < t.size()) {
    if (pi < p.size() && (p[pi] == '?' || p[pi] == t[ti])) { ++pi; ++ti; }
    else if (pi < p.size() && p[pi] == '*') { star = pi++; mark = ti; }
    else if (star != std::string::npos) { pi = star + 1; ti = ++mark; }
    else return false;
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

static bool any_match(const std::vector<std::string>& patterns, const std::string& name) {
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) { return glob_match(p, name); });
}

static bool is_ik_target(const std::string& name) {
  const std::string n = lower(name);
  return n.find("pole") != std::string::npos || n.find("target") != std::string::npos;
}

static bool is_end_marker(const std::string& name) {
  const std::string n = lower(name);
  return n.size() >= 3 && n.compare(n.size() - 3, 3, "end") == 0;
}

SkeletonBones build_bones(const Skin& skin, const std::vector<glm::dvec3>& pos, const JointRules& rules,
                          const std::function<bool(const glm::dvec3&)>& inside, double step, double max_length) {
  const size_t n = skin.joints.size();
  SkeletonBones out;
  out.role.assign(n, JointRole::Bone);
  out.segments.assign(n, {});
  std::vector<bool> ik(n);
  for (size_t j = 0; j < n; ++j) ik[j] = is_ik_target(skin.joints[j].name);
  std::vector<std::vector<int>> children(n);
  for (size_t j = 0; j < n; ++j)
    if (!ik[j] && skin.joints[j].parent >= 0) children[skin.joints[j].parent].push_back(int(j));

  for (size_t j = 0; j < n; ++j) {
    const std::string& name = skin.joints[j].name;
    JointRole role = JointRole::Bone;
    if (ik[j]) role = JointRole::IkTarget;
    else if (is_end_marker(name)) role = JointRole::EndMarker;
    const bool leaf = children[j].empty();
    if (role == JointRole::Bone && leaf && !inside(pos[j])) role = JointRole::LeafOutsideSkin;
    if (any_match(rules.exclude, name)) role = JointRole::Excluded;
    if (any_match(rules.include, name)) role = JointRole::Bone;
    out.role[j] = role;
    if (role != JointRole::Bone) continue;

    for (int c : children[j]) out.segments[j].push_back({pos[j], pos[c]});
    if (!leaf) continue;
    const int parent = skin.joints[j].parent;
    glm::dvec3 dir(0.0);
    if (parent >= 0 && glm::length(pos[j] - pos[parent]) > 0) dir = glm::normalize(pos[j] - pos[parent]);
    glm::dvec3 end = pos[j];
    if (glm::length(dir) > 0 && inside(pos[j])) {
      for (double t = step; t <= max_length; t += step) {
        const glm::dvec3 p = pos[j] + dir * t;
        if (!inside(p)) break;
        end = p;
      }
    }
    out.segments[j].push_back({pos[j], end});
  }
  return out;
}

}  // namespace aiw
