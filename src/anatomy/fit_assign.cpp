#include "anatomy/fit_assign.hpp"

#include "anatomy/mesh_edit.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace aiw {
namespace {

const std::vector<std::string> kPriority = {"head",    "neck",     "thorax",  "lumbar",  "pelvis",  "shoulder girdle",
                                            "scapula", "clavicle", "humerus", "forearm", "hand",    "femur",
                                            "shank",   "patella",  "foot",    "toes",    "fingers", "jaw"};

std::string title_of(const std::string& group) {
  if (group == "lumbar") return "lumbar spine";
  return group;
}

struct Chain {
  std::vector<int> joints;         // axial drivers, from the bottom up
  std::vector<glm::dvec3> points;  // their positions and, last, where the top one's piece ends
};

Chain axial_chain(const Humanoid& h, const std::vector<glm::dvec3>& p, const SegmentMaps& maps) {
  Chain c;
  for (const char* role : {"hips", "spine", "spine_t12", "neck", "head"}) {
    const auto it = h.roles.find(role);
    if (it != h.roles.end()) c.joints.insert(c.joints.end(), it->second.begin(), it->second.end());
  }
  std::stable_sort(c.joints.begin(), c.joints.end(),
                   [&](int a, int b) { return glm::dot(p[size_t(a)], h.up) < glm::dot(p[size_t(b)], h.up); });
  for (int j : c.joints) c.points.push_back(p[size_t(j)]);
  if (c.joints.empty()) return c;
  const int t1 = h.role_joint("spine_t1");
  if (c.joints.back() == h.role_joint("head") && maps.count("head"))
    c.points.push_back(maps.at("head").cf.origin +
                       maps.at("head").cf.axis * (maps.at("head").tf.length * maps.at("head").along));
  else if (t1 >= 0)
    c.points.push_back(p[size_t(t1)]);
  else
    c.points.push_back(c.points.back() +
                       h.up *
                           (c.points.size() > 1 ? glm::length(c.points.back() - c.points[c.points.size() - 2]) : 1.0));
  return c;
}

// The joint a limb bone goes to, or -1; `merged` says when it is not the bone's own role.
int limb_joint(const Humanoid& h, const Skin& skin, const std::string& group, const std::string& s, bool& merged) {
  auto j = [&](const std::string& role) { return h.role_joint(role + s); };
  auto first_of = [&](std::initializer_list<int> cands) {
    merged = false;
    bool own = true;
    for (int c : cands) {
      if (c >= 0) return merged = !own, c;
      own = false;
    }
    return -1;
  };
  const int ua = j("upper_arm");
  const int ua_parent = ua >= 0 ? skin.joints[size_t(ua)].parent : -1;
  if (group == "clavicle") return first_of({j("clavicle"), j("scapula"), ua_parent});
  if (group == "scapula") return first_of({j("scapula"), j("clavicle"), ua_parent});
  if (group == "humerus") return first_of({ua});
  if (group == "forearm") return first_of({j("forearm")});
  if (group == "hand") return first_of({j("hand"), j("forearm")});
  if (group == "fingers") return first_of({j("hand"), j("forearm")});
  if (group == "femur") return first_of({j("thigh")});
  if (group == "patella" || group == "shank") return first_of({j("shank"), j("thigh")});
  if (group == "foot") return first_of({j("foot"), j("shank")});
  if (group == "toes") return first_of({j("toes"), j("foot"), j("shank")});
  return -1;
}

}  // namespace

namespace {

struct Piece {
  size_t part;
  TriMesh mesh;
};

// An axial bone cut into the slabs of the rig's axial joints: each triangle goes to the highest joint
// at or below its centroid (the lowest joint takes what lies below it, down to `floor`).
std::map<int, TriMesh> slabs(const TriMesh& m, const Chain& c, const glm::dvec3& up, double floor) {
  std::map<int, TriMesh> out;
  for (const auto& t : m.triangles) {
    const double h = glm::dot(
        (glm::dvec3(m.positions[t.x]) + glm::dvec3(m.positions[t.y]) + glm::dvec3(m.positions[t.z])) / 3.0, up);
    if (h < floor) continue;
    size_t k = 0;
    while (k + 1 < c.joints.size() && glm::dot(c.points[k + 1], up) <= h) ++k;
    TriMesh& dst = out[c.joints[k]];
    dst.positions = m.positions;
    dst.triangles.push_back(t);
  }
  for (auto& [j, mesh] : out) mesh = compact_vertices(mesh);
  return out;
}

// A long bone of a free limb (humerus, forearm, hand, femur, shank, foot) stops at the next joint of its
// chain: the triangles whose centroid lies beyond the plane
// through the joint's only child, across the joint -> child segment, are that child's region (its own
// bone, or its GVB segment when the fit has none for it), so they are cut away. A rig's joints need
// not sit where the template's do (a toe joint behind the metatarsal heads, a knee high on the femur);
// without the cut the parent's bone would take the child's skin. Joints with several children (a hand
// with fingers, a chest with arms) and end joints keep the whole bone; so does a bone wholly beyond.
// The shoulder girdle is not cut: the clavicle and the scapula lie across their joints' segments (the
// scapula's blade hangs far from its AC -> GH segment), so a plane through the child says nothing there.
TriMesh up_to_child(const TriMesh& m, int joint, const Skin& skin, const std::vector<glm::dvec3>& p) {
  int child = -1;
  for (size_t k = 0; k < skin.joints.size(); ++k)
    if (skin.joints[k].parent == joint) {
      if (child >= 0) return m;
      child = int(k);
    }
  if (child < 0) return m;
  const glm::dvec3 a = p[size_t(joint)], d = p[size_t(child)] - a;
  const double len2 = glm::dot(d, d);
  if (len2 <= 0) return m;
  TriMesh out;
  out.positions = m.positions;
  for (const auto& t : m.triangles) {
    const glm::dvec3 c =
        (glm::dvec3(m.positions[t.x]) + glm::dvec3(m.positions[t.y]) + glm::dvec3(m.positions[t.z])) / 3.0;
    if (glm::dot(c - a, d) <= len2) out.triangles.push_back(t);
  }
  return out.triangles.empty() ? m : compact_vertices(out);
}

// The bone's name: its group with the most triangles (clavicle and scapula together count as the
// shoulder girdle; ties go to the earlier group of kPriority), with the side for limb groups.
FittedBone make_bone(int joint, const std::vector<Piece>& pieces, const std::vector<FittedPart>& parts) {
  FittedBone b;
  b.joint = joint;
  std::map<std::string, size_t> triangles;
  std::map<std::string, char> side_of;
  for (const Piece& pc : pieces) {
    const TemplatePart& tp = *parts[pc.part].part;
    b.mesh.append(pc.mesh);
    if (std::find(b.parts.begin(), b.parts.end(), tp.name) == b.parts.end()) b.parts.push_back(tp.name);
    triangles[tp.group] += pc.mesh.triangles.size();
    side_of[tp.group] = tp.side;
  }
  if (triangles.count("clavicle") && triangles.count("scapula")) {
    triangles["shoulder girdle"] = triangles["clavicle"] + triangles["scapula"];
    side_of["shoulder girdle"] = side_of["scapula"];
    triangles.erase("clavicle"), triangles.erase("scapula");
  }
  auto rank = [](const std::string& g) { return std::find(kPriority.begin(), kPriority.end(), g) - kPriority.begin(); };
  std::string main;
  for (const auto& [g, n] : triangles)
    if (main.empty() || n > triangles[main] || (n == triangles[main] && rank(g) < rank(main))) main = g;
  std::string name = title_of(main);
  const bool midline =
      main == "head" || main == "neck" || main == "thorax" || main == "lumbar" || main == "pelvis" || main == "jaw";
  if (midline)
    name[0] = char(std::toupper(static_cast<unsigned char>(name[0])));
  else
    name.insert(0, side_of[main] == 'L' ? "Left " : "Right ");
  b.name = b.beta_name = name;
  return b;
}

}  // namespace

std::vector<FittedBone> assign_bones(const TemplateSkeleton& t, const SegmentMaps& maps, const Humanoid& h,
                                     const Skin& skin, const std::vector<glm::dvec3>& p, std::vector<FittedPart>& parts,
                                     std::vector<std::string>& notes) {
  (void)t;
  const Chain chain = axial_chain(h, p, maps);
  // Game rigs give what lies below the hip joints to the thighs: the pelvis stops at their height.
  double floor = -INFINITY;
  if (h.has("thigh_r") && h.has("thigh_l"))
    floor = 0.5 * glm::dot(p[size_t(h.role_joint("thigh_r"))] + p[size_t(h.role_joint("thigh_l"))], h.up);
  std::map<int, std::vector<Piece>> by_joint;
  for (size_t i = 0; i < parts.size(); ++i) {
    FittedPart& f = parts[i];
    const TemplatePart& tp = *f.part;
    if (tp.kind != PartKind::Bone || !f.dropped.empty()) continue;
    const std::string s = tp.side == 'L' ? "_l" : "_r";
    int joint = -1;
    bool merged = false;
    if (tp.group == "fingers" && h.has("fingers" + s)) {
      f.dropped = "the rig's finger joints keep their own segments (one fingers mesh cannot drive them)";
      continue;
    }
    if (tp.group == "jaw")
      joint = h.has("jaw") ? h.role_joint("jaw") : h.role_joint("head"), merged = !h.has("jaw");
    else if (tp.level == "skull" && h.has("head"))
      joint = h.role_joint("head");
    else if (!tp.level.empty() && !chain.joints.empty()) {
      for (auto& [j, piece] : slabs(f.mesh, chain, h.up, floor)) by_joint[j].push_back({i, std::move(piece)});
      continue;
    } else {
      joint = limb_joint(h, skin, tp.group, s, merged);
    }
    if (joint < 0) {
      f.dropped = "no joint to drive";
      continue;
    }
    if (merged)
      notes.push_back(tp.name + ": the rig has no joint of its own for it; merged into " +
                      skin.joints[size_t(joint)].name);
    const bool long_bone = tp.group != "jaw" && tp.group != "clavicle" && tp.group != "scapula" && tp.level.empty();
    by_joint[joint].push_back({i, long_bone ? up_to_child(f.mesh, joint, skin, p) : f.mesh});
  }
  std::vector<FittedBone> bones;
  for (const auto& [joint, pieces] : by_joint) bones.push_back(make_bone(joint, pieces, parts));
  // Repeated names: the (first) bone with the most parts keeps it, the others get their joint's name.
  std::map<std::string, size_t> keeper;
  for (size_t i = 0; i < bones.size(); ++i) {
    const auto [it, fresh] = keeper.emplace(bones[i].beta_name, i);
    if (!fresh && bones[i].parts.size() > bones[it->second].parts.size()) it->second = i;
  }
  for (size_t i = 0; i < bones.size(); ++i)
    if (keeper[bones[i].beta_name] != i)
      bones[i].name = bones[i].beta_name + " (" + skin.joints[size_t(bones[i].joint)].name + ")";
  return bones;
}

}  // namespace aiw
