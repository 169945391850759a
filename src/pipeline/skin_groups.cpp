#include "pipeline/skin_groups.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "cpu/anatomic_distance.hpp"

namespace aiw {

std::string SkinGroup::label(const GltfDocument& doc) const {
  if (skins.size() == 1) {
    const std::string& name = doc.skins[size_t(skins[0])].name;
    return "skin " + std::to_string(skins[0]) + (name.empty() ? "" : " '" + name + "'");
  }
  std::string s = "skins ";
  for (size_t i = 0; i < skins.size(); ++i) s += (i ? ", " : "") + std::to_string(skins[i]);
  return s;
}

int SkinGroup::position_of(int skin) const {
  const auto it = std::find(skins.begin(), skins.end(), skin);
  return it == skins.end() ? -1 : int(it - skins.begin());
}

int SkinGroup::group_joint(int skin, int joint) const {
  const int k = position_of(skin);
  if (k < 0) return -1;
  const auto& map = local[size_t(k)];
  const auto it = std::find(map.begin(), map.end(), joint);
  return it == map.end() ? -1 : int(it - map.begin());
}

std::vector<std::vector<char>> allowed_bones(const SkinGroup& group, const std::vector<int>& bone_joint) {
  if (group.joint_sets < 2) return {};
  const size_t nb = bone_joint.size();
  std::vector<std::vector<char>> allowed(size_t(group.joint_sets), std::vector<char>(nb, 0));
  for (size_t k = 0; k < group.skins.size(); ++k)
    for (size_t b = 0; b < nb; ++b)
      allowed[size_t(group.joint_set[k])][b] |= group.local[k][size_t(bone_joint[b])] >= 0;
  return allowed;
}

void mask_foreign_bones(const SkinGroup& group, const std::vector<int>& vertex_joint_set,
                        const std::vector<int>& bone_joint, std::vector<uint32_t>& sampled) {
  if (group.joint_sets < 2) return;
  const size_t nb = bone_joint.size();
  const std::vector<std::vector<char>> allowed = allowed_bones(group, bone_joint);
  for (size_t v = 0; v < vertex_joint_set.size(); ++v)
    for (size_t b = 0; b < nb; ++b)
      if (!allowed[size_t(vertex_joint_set[v])][b]) sampled[v * nb + b] = kUnreached;
}

namespace {

bool frames_agree(const glm::dmat4& a, const glm::dmat4& b, double scale) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (std::abs(a[c][r] - b[c][r]) > 1e-4) return false;
  return glm::length(glm::dvec3(a[3]) - glm::dvec3(b[3])) <= 1e-4 * scale;
}

// Whether skin s can join group g: it shares a joint node, and every shared node has the same bind frame.
bool joins(const GltfDocument& doc, const SkinGroup& g, int s, const std::map<int, int>& group_joint_of_node,
           double scale) {
  bool shares = false;
  for (const SkinJoint& j : doc.skins[size_t(s)].joints) {
    const auto it = group_joint_of_node.find(j.node);
    if (it == group_joint_of_node.end()) continue;
    shares = true;
    const SkinJoint& mine = g.skeleton.joints[size_t(it->second)];
    if (!frames_agree(glm::inverse(mine.inverse_bind), glm::inverse(j.inverse_bind), scale)) return false;
  }
  return shares;
}

void add_skin(const GltfDocument& doc, SkinGroup& g, int s, std::map<int, int>& group_joint_of_node) {
  const Skin& skin = doc.skins[size_t(s)];
  for (const SkinJoint& j : skin.joints)
    if (group_joint_of_node.emplace(j.node, int(g.skeleton.joints.size())).second) g.skeleton.joints.push_back(j);
  g.skins.push_back(s);
}

// Parents, tips and the per-skin maps of a complete group.
void finish(const GltfDocument& doc, SkinGroup& g, const std::map<int, int>& group_joint_of_node) {
  Skin& sk = g.skeleton;
  const Skin& first = doc.skins[size_t(g.skins[0])];
  sk.index = first.index;
  sk.name = first.name;
  sk.skeleton = first.skeleton;
  std::set<int> above_joint;  // nodes with a group joint below them
  for (const auto& [node, u] : group_joint_of_node)
    for (int a = doc.node_parent[size_t(node)]; a != -1 && above_joint.insert(a).second;
         a = doc.node_parent[size_t(a)]) {}
  for (SkinJoint& j : sk.joints) {
    j.parent = -1;
    for (int a = doc.node_parent[size_t(j.node)]; a != -1 && j.parent < 0; a = doc.node_parent[size_t(a)]) {
      const auto it = group_joint_of_node.find(a);
      if (it != group_joint_of_node.end()) j.parent = it->second;
    }
    std::vector<TipNode> tips;
    for (const TipNode& t : j.tips)
      if (!group_joint_of_node.count(t.node) && !above_joint.count(t.node)) tips.push_back(t);
    j.tips = std::move(tips);
  }
  std::vector<std::set<int>> sets;
  for (int s : g.skins) {
    const Skin& skin = doc.skins[size_t(s)];
    std::vector<int> local(sk.joints.size(), -1);
    std::set<int> nodes;
    for (size_t j = 0; j < skin.joints.size(); ++j) {
      local[size_t(group_joint_of_node.at(skin.joints[j].node))] = int(j);
      nodes.insert(skin.joints[j].node);
    }
    g.local.push_back(std::move(local));
    const auto it = std::find(sets.begin(), sets.end(), nodes);
    g.joint_set.push_back(int(it - sets.begin()));
    if (it == sets.end()) sets.push_back(nodes);
  }
  g.joint_sets = int(sets.size());
}

}  // namespace

std::vector<SkinGroup> group_skins(const GltfDocument& doc, double scale) {
  std::vector<SkinGroup> groups;
  std::vector<std::map<int, int>> node_maps;  // per group: node -> group joint
  for (size_t s = 0; s < doc.skins.size(); ++s) {
    const bool used = std::any_of(doc.primitives.begin(), doc.primitives.end(),
                                  [&](const SkinnedPrimitive& p) { return p.skin == int(s); });
    if (!used) continue;
    size_t g = 0;
    while (g < groups.size() && !joins(doc, groups[g], int(s), node_maps[g], scale)) ++g;
    if (g == groups.size()) groups.emplace_back(), node_maps.emplace_back();
    add_skin(doc, groups[g], int(s), node_maps[g]);
  }
  for (size_t g = 0; g < groups.size(); ++g) finish(doc, groups[g], node_maps[g]);
  return groups;
}

std::vector<SkinGroup> group_skins(const GltfDocument& doc) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& p : doc.primitives)
    for (const auto& v : p.positions) lo = glm::min(lo, glm::dvec3(v)), hi = glm::max(hi, glm::dvec3(v));
  return group_skins(doc, glm::length(hi - lo));
}

}  // namespace aiw
