#include "pipeline/skin_union.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"

namespace aiw {

bool same_skeleton(const Skin& a, const Skin& b) {
  if (a.joints.size() != b.joints.size()) return false;
  std::map<int, const SkinJoint*> by_node;
  for (const auto& j : a.joints) by_node[j.node] = &j;
  for (const auto& j : b.joints) {
    const auto it = by_node.find(j.node);
    if (it == by_node.end()) return false;
    double scale = 0, diff = 0;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) {
        scale = std::max(scale, std::abs(j.inverse_bind[c][r]));
        diff = std::max(diff, std::abs(j.inverse_bind[c][r] - it->second->inverse_bind[c][r]));
      }
    if (diff > 1e-6 * std::max(scale, 1e-30)) return false;
  }
  return true;
}

SkinUnion union_skins(const GltfDocument& doc, int skin) {
  SkinUnion u;
  std::vector<int> group;
  for (size_t s = 0; s < doc.skins.size(); ++s)
    if (int(s) == skin || same_skeleton(doc.skins[s], doc.skins[size_t(skin)])) group.push_back(int(s));
  size_t moving = 0;
  for (const auto& p : doc.primitives)
    if (p.skin != group.front() && std::find(group.begin(), group.end(), p.skin) != group.end()) ++moving;
  if (moving == 0) return u;
  u.doc = doc;
  u.target = group.front();
  for (auto& p : u.doc.primitives)
    if (p.skin != u.target && std::find(group.begin(), group.end(), p.skin) != group.end())
      p.skin = u.target, ++u.merged;
  return u;
}

void remap_to_own_skins(const GltfDocument& original, const SkinUnion& u,
                        std::vector<PrimitiveInfluences>& influences) {
  if (u.merged == 0) return;
  const Skin& target = original.skins[size_t(u.target)];
  for (size_t i = 0; i < original.primitives.size(); ++i) {
    const int own = original.primitives[i].skin;
    if (own == u.target || u.doc.primitives[i].skin != u.target) continue;
    std::map<int, uint16_t> index_of_node;
    for (size_t j = 0; j < original.skins[size_t(own)].joints.size(); ++j)
      index_of_node[original.skins[size_t(own)].joints[j].node] = uint16_t(j);
    for (auto& row : influences[i].joints)
      for (auto& j : row) {
        const auto it = index_of_node.find(target.joints[j].node);
        if (it == index_of_node.end())
          fail(ErrorKind::Internal,
               "skin union: a joint of the merged skin is missing from skin " + std::to_string(own));
        j = it->second;
      }
  }
}

}  // namespace aiw
