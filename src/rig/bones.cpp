// Joint roles and bone segments for GVB sources (the rules are listed in bones.hpp).
#include "rig/bones.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "rig/tip_nodes.hpp"

namespace aiw {

const char* joint_role_name(JointRole r) {
  switch (r) {
    case JointRole::Bone: return "bone";
    case JointRole::EndMarker: return "end marker";
    case JointRole::IkTarget: return "IK target";
    case JointRole::Excluded: return "excluded";
    case JointRole::LeafOutsideSkin: return "leaf outside the skin";
    case JointRole::FarOutside: return "far outside the skin";
    case JointRole::NoVoxel: return "no voxel in the skin";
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
    if (pi < p.size() && (p[pi] == '?' || p[pi] == t[ti])) {
      ++pi;
      ++ti;
    } else if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = ti;
    } else if (star != std::string::npos) {
      pi = star + 1;
      ti = ++mark;
    } else
      return false;
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

namespace {

bool any_match(const std::vector<std::string>& patterns, const std::string& name) {
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) { return glob_match(p, name); });
}

bool is_ik_target(const std::string& name) {
  const std::string n = lower(name);
  return n.find("pole") != std::string::npos || n.find("target") != std::string::npos;
}

bool is_end_marker(const std::string& name) {
  const std::string n = lower(name);
  return n.size() >= 3 && n.compare(n.size() - 3, 3, "end") == 0;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The rig as the rules see it.
struct Rig {
  const Skin& skin;
  const std::vector<glm::dvec3>& pos;
  const std::vector<glm::dmat4>& frame;
  std::vector<std::vector<int>> children;     // child joints, IK targets aside
  std::vector<std::vector<glm::dvec3>> tips;  // tip nodes' bind positions
};

double median_bone_length(const Rig& rig) {
  std::vector<double> lengths;
  for (size_t j = 0; j < rig.pos.size(); ++j) {
    for (int c : rig.children[j]) lengths.push_back(glm::length(rig.pos[c] - rig.pos[j]));
    for (const glm::dvec3& t : rig.tips[j]) lengths.push_back(glm::length(t - rig.pos[j]));
  }
  lengths.erase(std::remove_if(lengths.begin(), lengths.end(), [](double l) { return !(l > 0); }), lengths.end());
  if (lengths.empty()) return 0;
  std::sort(lengths.begin(), lengths.end());
  const size_t m = lengths.size() / 2;
  return lengths.size() % 2 ? lengths[m] : 0.5 * (lengths[m - 1] + lengths[m]);
}

// Joints ordered parents before children.
std::vector<int> parent_first(const Skin& skin) {
  const size_t n = skin.joints.size();
  std::vector<int> depth(n, 0), order(n);
  for (size_t j = 0; j < n; ++j)
    for (int a = skin.joints[j].parent; a >= 0 && depth[j] <= int(n); a = skin.joints[a].parent) ++depth[j];
  for (size_t j = 0; j < n; ++j) order[j] = int(j);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] < depth[b]; });
  return order;
}

// Distance from p to the nearest traversable voxel's centre (0 inside the skin), or infinity beyond `limit`.
double distance_to_skin(const SkinQuery& q, const glm::dvec3& p, double limit) {
  if (q.inside(p)) return 0;
  glm::dvec3 c;
  return q.nearest(p, limit, c) ? glm::length(c - p) : std::numeric_limits<double>::infinity();
}

// From `from` along unit `dir` while inside the skin, stopping one voxel before any point of `stops`.
Segment ray(const SkinQuery& q, const glm::dvec3& from, const glm::dvec3& dir, const std::vector<glm::dvec3>& stops) {
  glm::dvec3 end = from;
  for (double t = q.step; t <= q.max_length; t += q.step) {
    const glm::dvec3 p = from + dir * t;
    if (!q.inside(p)) break;
    if (std::any_of(stops.begin(), stops.end(), [&](const glm::dvec3& s) { return glm::length(p - s) < q.voxel; }))
      break;
    end = p;
  }
  return {from, end};
}

// Whether p lies along direction `dir` from joint j (within about 18 degrees).
bool along(const Rig& rig, size_t j, const glm::dvec3& p, const glm::dvec3& dir) {
  const glm::dvec3 d = p - rig.pos[j];
  return glm::length(d) > 0 && glm::dot(glm::normalize(d), dir) > 0.95;
}

// Whether any of joint j's child nodes (child joints, tip nodes) lies along `dir` from it.
bool child_along(const Rig& rig, size_t j, const glm::dvec3& dir, bool with_tips) {
  for (int c : rig.children[j])
    if (along(rig, j, rig.pos[c], dir)) return true;
  if (with_tips)
    for (const glm::dvec3& t : rig.tips[j])
      if (along(rig, j, t, dir)) return true;
  return false;
}

// Roles from names, far-joints, and the user's globs; the rule that decided each.
void assign_roles(const Rig& rig, const JointRules& rules, const SkinQuery& q, SkeletonBones& out) {
  const size_t n = rig.pos.size();
  for (size_t j = 0; j < n; ++j) {
    const std::string& name = rig.skin.joints[j].name;
    if (is_ik_target(name))
      out.role[j] = JointRole::IkTarget, out.rule[j] = "name contains 'pole' or 'target'";
    else if (is_end_marker(name))
      out.role[j] = JointRole::EndMarker, out.rule[j] = "name ends in 'end'";
  }
  for (size_t j = 0; j < n; ++j) out.distance[j] = distance_to_skin(q, rig.pos[j], 4 * out.far_distance);
  if (rules.rules.far_joints && out.far_distance > 0)
    for (int j : parent_first(rig.skin)) {
      if (out.role[j] != JointRole::Bone) continue;
      const double d = out.distance[size_t(j)];
      const int parent = rig.skin.joints[j].parent;
      if (d > out.far_distance) {
        out.role[j] = JointRole::FarOutside;
        out.rule[j] = "far-joints: farther than " + fixed(out.far_distance / q.voxel, 1) +
                      " voxels (half the median bone length) from the skin";
      } else if (d > 0 && !rig.children[j].empty() && parent >= 0 && out.role[parent] == JointRole::FarOutside &&
                 !(out.axis.found && child_along(rig, size_t(j), out.axis.direction(rig.frame[j]), false))) {
        out.role[j] = JointRole::FarOutside;
        out.rule[j] = "far-joints: outside the skin, under a joint far outside it";
      }
    }
  for (size_t j = 0; j < n; ++j) {
    const std::string& name = rig.skin.joints[j].name;
    if (any_match(rules.exclude, name)) out.role[j] = JointRole::Excluded, out.rule[j] = "--exclude-joints";
    if (any_match(rules.include, name)) out.role[j] = JointRole::Bone, out.rule[j] = "--include-joints";
  }
}

// The segments of weighted joint j, and the rule(s) that made them.
void joint_segments(const Rig& rig, size_t j, const JointRules& rules, const SkinQuery& q, SkeletonBones& out) {
  std::vector<Segment>& segs = out.segments[j];
  std::vector<std::string> parts;
  // axis-children: a bone with a child along the file's bone axis is the segment to it (its tail in the authoring
  // tool); children off the axis (the legs under the hips, the ears under the neck) hang from its side
  const bool on_axis =
      rules.rules.axis_children && out.axis.found && child_along(rig, j, out.axis.direction(rig.frame[j]), false);
  size_t side = 0;
  for (int c : rig.children[j]) {
    if (on_axis && !along(rig, j, rig.pos[c], out.axis.direction(rig.frame[j]))) {
      ++side;
      continue;
    }
    segs.push_back({rig.pos[j], rig.pos[c]});
  }
  if (!rig.children[j].empty())
    parts.push_back(side ? "child joints along the bone axis (axis-children)" : "child joints");
  const bool leaf = rig.children[j].empty();
  const bool tips = rules.rules.tip_nodes && leaf && !rig.tips[j].empty();
  if (tips) {
    for (const glm::dvec3& t : rig.tips[j]) segs.push_back({rig.pos[j], t});
    parts.push_back("tip-nodes");
  }
  const bool inside = q.inside(rig.pos[j]);
  if (out.axis.found && inside) {
    const glm::dvec3 dir = out.axis.direction(rig.frame[j]);
    if (!child_along(rig, j, dir, rules.rules.tip_nodes)) {
      std::vector<glm::dvec3> stops;
      for (size_t k = 0; k < rig.pos.size(); ++k)
        if (k != j && out.role[k] == JointRole::Bone && glm::length(rig.pos[k] - rig.pos[j]) > q.voxel)
          stops.push_back(rig.pos[k]);
      segs.push_back(ray(q, rig.pos[j], dir, stops));
      parts.push_back("bone-axis " + out.axis.name());
    }
  }
  if (leaf && !tips && parts.empty()) {  // docs/method.md: a leaf continues its parent's direction
    const int parent = rig.skin.joints[j].parent;
    glm::dvec3 dir(0.0);
    if (parent >= 0 && glm::length(rig.pos[j] - rig.pos[parent]) > 0)
      dir = glm::normalize(rig.pos[j] - rig.pos[parent]);
    segs.push_back(glm::length(dir) > 0 && inside ? ray(q, rig.pos[j], dir, {}) : Segment{rig.pos[j], rig.pos[j]});
    parts.push_back(glm::length(dir) > 0 && inside ? "parent direction" : "point");
  }
  std::string rule = out.rule[j].empty() ? "" : out.rule[j] + "; ";
  for (size_t i = 0; i < parts.size(); ++i) rule += (i ? " + " : "") + parts[i];
  out.rule[j] = rule;
}

}  // namespace

SkeletonBones build_bones(const Skin& skin, const BindPose& pose, const JointRules& rules, const SkinQuery& q) {
  const size_t n = skin.joints.size();
  Rig rig{skin, pose.position, pose.bind_world, std::vector<std::vector<int>>(n), tip_positions(skin, pose.bind_world)};
  std::vector<bool> ik(n);
  for (size_t j = 0; j < n; ++j) ik[j] = is_ik_target(skin.joints[j].name);
  for (size_t j = 0; j < n; ++j)
    if (!ik[j] && skin.joints[j].parent >= 0) rig.children[skin.joints[j].parent].push_back(int(j));

  SkeletonBones out;
  out.role.assign(n, JointRole::Bone);
  out.rule.assign(n, "");
  out.segments.assign(n, {});
  out.distance.assign(n, 0.0);
  out.median_bone_length = median_bone_length(rig);
  out.far_distance = 0.5 * out.median_bone_length;
  if (rules.rules.bone_axis) {
    std::vector<std::vector<glm::dvec3>> child_points = rig.tips;
    for (size_t j = 0; j < n; ++j)
      for (int c : rig.children[j]) child_points[j].push_back(pose.position[c]);
    out.axis = detect_bone_axis(pose.bind_world, child_points);
  }
  assign_roles(rig, rules, q, out);

  for (size_t j = 0; j < n; ++j) {
    if (out.role[j] != JointRole::Bone) continue;
    const bool included = out.rule[j] == "--include-joints";
    if (!rules.rules.near_joints && !included && rig.children[j].empty() && !q.inside(pose.position[j])) {
      out.role[j] = JointRole::LeafOutsideSkin;
      out.rule[j] = "leaf outside the skin";
      continue;
    }
    joint_segments(rig, j, rules, q, out);
    if (q.crosses(out.segments[j])) continue;
    glm::dvec3 c;
    const double limit = included ? q.max_length : out.far_distance;
    if ((rules.rules.near_joints || included) && q.nearest(pose.position[j], limit, c)) {
      out.segments[j] = {{c, c}};
      out.rule[j] = (included ? "--include-joints; " : "") + std::string("near-joints: the nearest voxel");
    } else {
      out.role[j] = JointRole::NoVoxel;
      out.rule[j] = "no traversable voxel on its segments";
      out.segments[j].clear();
    }
  }
  return out;
}

}  // namespace aiw
