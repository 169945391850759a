#include "anatomy/template_joints.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "anatomy/girth.hpp"
#include "anatomy/mesh_query.hpp"
#include "anatomy/sphere_fit.hpp"
#include "core/error.hpp"
#include "io/obj_io.hpp"

namespace aiw {
namespace {

using Points = std::vector<glm::dvec3>;

Points points_of(const TriMesh& m) { return Points(m.positions.begin(), m.positions.end()); }

// The `fraction` of the points with the largest dot(p, direction), at least `at_least` of them.
Points extreme_points(Points p, const glm::dvec3& direction, double fraction, size_t at_least = 1) {
  std::sort(p.begin(), p.end(), [&](const glm::dvec3& a, const glm::dvec3& b) {
    const double da = glm::dot(a, direction), db = glm::dot(b, direction);
    return da != db ? da > db : (a.x != b.x ? a.x < b.x : (a.y != b.y ? a.y < b.y : a.z < b.z));
  });
  p.resize(std::min(p.size(), std::max(at_least, size_t(std::llround(fraction * double(p.size()))))));
  return p;
}

glm::dvec3 centroid(const Points& p) {
  glm::dvec3 c(0.0);
  for (const auto& q : p) c += q;
  return c / double(std::max<size_t>(1, p.size()));
}

glm::dvec3 extreme_point(const TriMesh& m, const glm::dvec3& direction) {
  return extreme_points(points_of(m), direction, 0.0)[0];
}

glm::dvec3 on_midline(glm::dvec3 p) {
  p.x = 0;
  return p;
}

struct Rules {
  const TemplateSkeleton& t;
  const TriMesh& mesh(const std::string& name) const {
    for (const auto& p : t.parts)
      if (p.name == name) return p.mesh;
    fail(ErrorKind::Internal, "template: no part '" + name + "'");
  }
};

// The two extreme vertices across `medial` among the `fraction` lowest vertices: an epicondyle pair.
std::pair<glm::dvec3, glm::dvec3> epicondyles(const TriMesh& bone, const glm::dvec3& medial, double fraction) {
  const Points low = extreme_points(points_of(bone), -kTemplateUp, fraction, 2);
  const auto [lo, hi] = std::minmax_element(low.begin(), low.end(), [&](const glm::dvec3& a, const glm::dvec3& b) {
    return glm::dot(a, medial) < glm::dot(b, medial);
  });
  return {*lo, *hi};  // lateral, medial
}

// Centre of the sphere through the vertices within `cap_mm` of the bone's highest vertex: the head
// of a femur or humerus (the trochanter and the tubercles lie farther away).
glm::dvec3 head_centre(const TriMesh& bone, double cap_mm) {
  const glm::dvec3 top = extreme_point(bone, kTemplateUp);
  Points cap;
  for (const auto& p : points_of(bone))
    if (glm::length(p - top) <= cap_mm) cap.push_back(p);
  return fit_sphere(cap);
}

void side_joints(const Rules& R, char side, TemplateSkeleton& t) {
  const std::string S = side == 'R' ? "Right " : "Left ", s = side == 'R' ? "_r" : "_l";
  const glm::dvec3 medial = side == 'R' ? glm::dvec3(1, 0, 0) : glm::dvec3(-1, 0, 0);
  t.joints["hip" + s] = head_centre(R.mesh(S + "femur"), 30.0);
  const auto [kl, km] = epicondyles(R.mesh(S + "femur"), medial, 0.05);
  t.joints["knee" + s] = 0.5 * (kl + km);
  t.axes["knee" + s] = glm::normalize(km - kl);
  const TriMesh& tibia = R.mesh(S + "tibia");
  const double tibia_mid = glm::dot(centroid(points_of(tibia)), medial);
  Points medial_half;
  for (const auto& p : points_of(tibia))
    if (glm::dot(p, medial) >= tibia_mid) medial_half.push_back(p);
  const glm::dvec3 mm = extreme_points(medial_half, -kTemplateUp, 0.0)[0],
                   lm = extreme_point(R.mesh(S + "fibula"), -kTemplateUp);
  t.joints["ankle" + s] = 0.5 * (mm + lm);
  t.axes["ankle" + s] = glm::normalize(mm - lm);
  t.joints["toe" + s] = centroid(extreme_points(points_of(R.mesh(S + "foot")), kTemplateAnterior, 0.04));
  t.joints["toe_tip" + s] = extreme_point(R.mesh(S + "toes"), kTemplateAnterior);
  const TriMesh& clavicle = R.mesh(S + "clavicle");
  t.joints["sc" + s] = centroid(extreme_points(points_of(clavicle), medial, 0.05));
  t.joints["ac" + s] = centroid(extreme_points(points_of(clavicle), -medial, 0.05));
  t.joints["gh" + s] = head_centre(R.mesh(S + "humerus"), 30.0);
  const auto [el, em] = epicondyles(R.mesh(S + "humerus"), medial, 0.05);
  t.joints["elbow" + s] = 0.5 * (el + em);
  t.axes["elbow" + s] = glm::normalize(em - el);
  const glm::dvec3 rs = extreme_point(R.mesh(S + "radius"), -kTemplateUp),
                   us = extreme_point(R.mesh(S + "ulna"), -kTemplateUp);
  t.joints["wrist" + s] = 0.5 * (rs + us);
  t.axes["wrist" + s] = glm::normalize(us - rs);
  t.joints["hand_tip" + s] = extreme_point(R.mesh(S + "fingers"), -kTemplateUp);
}

void axial_joints(const Rules& R, TemplateSkeleton& t) {
  for (const auto& p : t.parts) {
    if (p.kind != PartKind::Bone || p.level.empty() || p.level == "skull" || p.level == "S1") continue;
    if (p.name.find("vertebra") == std::string::npos && p.name.find("(C") == std::string::npos) continue;
    t.levels[p.level] = centroid(extreme_points(points_of(p.mesh), kTemplateAnterior, 0.30));
  }
  t.levels["S1"] = centroid(extreme_points(points_of(R.mesh("Sacrum")), kTemplateUp, 0.05));
  t.joints["hip_mid"] = 0.5 * (t.joints.at("hip_r") + t.joints.at("hip_l"));
  t.joints["t1"] = on_midline(centroid(points_of(R.mesh("T1 vertebra"))));
  t.joints["t12"] = on_midline(centroid(points_of(R.mesh("T12 vertebra"))));
  t.joints["neck_base"] = 0.5 * (t.levels.at("C7") + t.levels.at("T1"));
  t.joints["head"] = on_midline(centroid(points_of(R.mesh("Atlas (C1)"))));
  t.joints["head_top"] = on_midline(extreme_point(R.mesh("Skull"), kTemplateUp));
}

std::vector<TemplateSegment> segments() {
  std::vector<TemplateSegment> s = {{"torso", "hip_mid", "neck_base", "anterior", "", {}, {}},
                                    {"torso_t12", "t12", "t1", "anterior", "torso", {}, {}},
                                    {"neck", "neck_base", "head", "anterior", "", {}, {}},
                                    {"head", "head", "head_top", "anterior", "", {}, {}}};
  for (const char* side : {"_r", "_l"}) {
    const std::string x = side;
    s.push_back({"girdle" + x, "sc" + x, "gh" + x, "anterior", "", {}, {}});
    s.push_back({"upper_arm" + x, "gh" + x, "elbow" + x, "anterior", "", {}, {}});
    s.push_back({"forearm" + x, "elbow" + x, "wrist" + x, "anterior", "", {}, {}});
    s.push_back({"hand" + x, "wrist" + x, "hand_tip" + x, "anterior", "", {}, {}});
    s.push_back({"thigh" + x, "hip" + x, "knee" + x, "anterior", "", {}, {}});
    s.push_back({"shank" + x, "knee" + x, "ankle" + x, "anterior", "", {}, {}});
    s.push_back({"foot" + x, "ankle" + x, "toe_tip" + x, "up", "", {}, {}});
  }
  return s;
}

// The segment that carries a bone of `group` on `side`.
std::string bone_segment(const std::string& group, char side) {
  const std::string x = side == 'L' ? "_l" : "_r";
  if (group == "head" || group == "jaw") return "head";
  if (group == "neck") return "neck";
  if (group == "thorax" || group == "lumbar" || group == "pelvis") return "torso";
  if (group == "clavicle" || group == "scapula") return "girdle" + x;
  if (group == "humerus") return "upper_arm" + x;
  if (group == "forearm") return "forearm" + x;
  if (group == "hand" || group == "fingers") return "hand" + x;
  if (group == "femur") return "thigh" + x;
  if (group == "patella" || group == "shank") return "shank" + x;
  if (group == "foot" || group == "toes") return "foot" + x;
  fail(ErrorKind::Internal, "template: bone group '" + group + "' has no segment");
}

// A muscle's segment (of the nearest bone of most of its vertices) and its blend list (segments with a
// bone within `touch_mm` of it, or whose bones are the nearest to at least 5% of its vertices), in the
// template's segment order.
void muscle_segments(TemplateSkeleton& t, double touch_mm) {
  std::vector<const TemplatePart*> bones;
  std::vector<TriangleBvh> bvh;
  for (const auto& p : t.parts)
    if (p.kind == PartKind::Bone) bones.push_back(&p), bvh.emplace_back(p.mesh);
  for (auto& m : t.parts) {
    if (m.kind != PartKind::Muscle) continue;
    std::map<std::string, size_t> nearest_votes;
    std::set<std::string> touched;
    for (const auto& v : m.mesh.positions) {
      double best = INFINITY;
      int nearest = -1;
      for (size_t b = 0; b < bones.size(); ++b) {
        const auto hit = bvh[b].nearest(glm::dvec3(v), best);
        if (hit.triangle >= 0 && hit.distance < best) best = hit.distance, nearest = int(b);
        if (hit.triangle >= 0 && hit.distance <= touch_mm) touched.insert(bones[b]->segment);
      }
      if (nearest >= 0) ++nearest_votes[bones[size_t(nearest)]->segment];
    }
    m.segment = std::max_element(nearest_votes.begin(), nearest_votes.end(), [](const auto& a, const auto& b) {
                  return a.second < b.second;
                })->first;
    for (const auto& [segment, votes] : nearest_votes)
      if (20 * votes >= m.mesh.positions.size()) touched.insert(segment);
    m.blend.clear();
    for (const auto& s : t.segments)
      if (touched.count(s.name)) m.blend.push_back(s.name);
  }
}

}  // namespace

glm::dvec3 centroid_of_extreme_points(const TriMesh& mesh, const glm::dvec3& direction, double fraction) {
  return centroid(extreme_points(points_of(mesh), direction, fraction));
}

TemplateSkeleton compute_template_skeleton(const std::string& dir, const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& s) {
    if (log) log(s);
  };
  TemplateSkeleton t;
  t.dir = dir;
  for (const CatalogPart& c : template_catalog()) {
    TemplatePart p;
    p.name = c.name, p.group = c.group, p.level = c.level, p.file = c.file(), p.kind = c.kind, p.side = c.side;
    p.mesh = load_obj((std::filesystem::path(dir) / p.file).string());
    if (c.kind == PartKind::Bone) p.segment = bone_segment(c.group, c.side), p.blend = {p.segment};
    t.parts.push_back(std::move(p));
  }
  say("read " + std::to_string(t.parts.size()) + " parts");
  const Rules R{t};
  side_joints(R, 'R', t);
  side_joints(R, 'L', t);
  axial_joints(R, t);
  say("placed " + std::to_string(t.joints.size()) + " joints and " + std::to_string(t.levels.size()) + " spine levels");
  t.segments = segments();
  muscle_segments(t, 10.0);
  say("assigned the muscles to segments");
  measure_template_girth(t);
  say("measured the girth of " + std::to_string(t.segments.size()) + " segments");
  return t;
}

}  // namespace aiw
