#include "anatomy/fit_character.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "pipeline/skin_groups.hpp"

namespace aiw {

Character character_of(const GltfDocument& doc) {
  Character c;
  std::vector<size_t> triangles(doc.skins.size(), 0);
  for (const auto& p : doc.primitives)
    if (p.skin >= 0) triangles[size_t(p.skin)] += p.triangles.size();
  const auto most = std::max_element(triangles.begin(), triangles.end());
  if (most == triangles.end() || *most == 0)
    fail(ErrorKind::Input, doc.path + ": no skinned triangles; the anatomy fit needs a skinned mesh");
  c.skin = int(most - triangles.begin());
  c.skins = skins_bound_with(doc, c.skin);
  for (const auto& p : doc.primitives) {
    if (std::find(c.skins.begin(), c.skins.end(), p.skin) == c.skins.end()) continue;
    TriMesh m;
    m.positions = p.positions;
    m.triangles = p.triangles;
    c.mesh.append(m);
  }
  const double diag = glm::length(c.mesh.bbox_max() - c.mesh.bbox_min());
  c.pose = joint_bind_positions(doc.skins[size_t(c.skin)], diag, c.warnings);
  return c;
}

std::vector<int> skins_bound_with(const GltfDocument& doc, int skin) {
  const bool alone = std::all_of(doc.primitives.begin(), doc.primitives.end(),
                                 [&](const SkinnedPrimitive& p) { return p.skin < 0 || p.skin == skin; });
  if (alone) return {skin};  // one skin: nothing to group (and no node hierarchy needed)
  for (const SkinGroup& g : group_skins(doc))
    if (g.position_of(skin) >= 0) return g.skins;
  return {skin};
}

GridSpec character_grid(const Character& c, int resolution) {
  return make_grid(c.mesh.bbox_min(), c.mesh.bbox_max(), resolution);
}

}  // namespace aiw
