#include "anatomy/fit_deform.hpp"

#include <map>
#include <memory>

#include "anatomy/mesh_query.hpp"

namespace aiw {
namespace {

constexpr double kBlendMm = 10.0;

// Per segment: the template bones it carries, for the blend weights' distances.
std::map<std::string, std::unique_ptr<TriangleBvh>> segment_bones(const TemplateSkeleton& t) {
  std::map<std::string, TriMesh> merged;
  for (const auto& p : t.parts)
    if (p.kind == PartKind::Bone) merged[p.segment].append(p.mesh);
  std::map<std::string, std::unique_ptr<TriangleBvh>> out;
  for (const auto& [name, mesh] : merged) out[name] = std::make_unique<TriangleBvh>(mesh);
  return out;
}

TriMesh blend_muscle(const TriMesh& m, const std::vector<const SegmentMap*>& maps,
                     const std::vector<const TriangleBvh*>& bones) {
  TriMesh out = m;
  std::vector<double> w(maps.size());
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const glm::dvec3 p(m.positions[v]);
    double sum = 0;
    for (size_t s = 0; s < maps.size(); ++s) {
      const double d = bones[s] ? bones[s]->nearest(p).distance : 1e6;
      w[s] = 1.0 / ((d * d + kBlendMm * kBlendMm) * (d * d + kBlendMm * kBlendMm));
      sum += w[s];
    }
    glm::dvec3 q(0.0);
    for (size_t s = 0; s < maps.size(); ++s) q += (w[s] / sum) * maps[s]->apply(p);
    out.positions[v] = glm::vec3(q);
  }
  return out;
}

}  // namespace

std::vector<FittedPart> deform_parts(const TemplateSkeleton& t, const SegmentMaps& maps) {
  const auto bones = segment_bones(t);
  std::vector<FittedPart> out;
  for (const TemplatePart& p : t.parts) {
    FittedPart f;
    f.part = &p;
    if (!maps.count(p.segment)) {
      f.dropped = "no joints for the " + p.segment + " segment";
      out.push_back(std::move(f));
      continue;
    }
    std::vector<const SegmentMap*> used;
    std::vector<const TriangleBvh*> near;
    for (const std::string& s : p.kind == PartKind::Bone ? std::vector<std::string>{p.segment} : p.blend) {
      if (!maps.count(s)) continue;
      used.push_back(&maps.at(s));
      near.push_back(bones.count(s) ? bones.at(s).get() : nullptr);
      f.segments.push_back(s);
    }
    if (used.size() == 1) {
      f.mesh = p.mesh;
      for (auto& v : f.mesh.positions) v = glm::vec3(used[0]->apply(glm::dvec3(v)));
    } else {
      f.mesh = blend_muscle(p.mesh, used, near);
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace aiw
