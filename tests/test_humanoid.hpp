// A synthetic humanoid for the anatomy-fit tests: a chunky capsule body (torso, neck, head, arms in a
// T-pose, legs, feet) with a known skeleton, built in memory as a GltfDocument (glTF frame: +Y up, the
// character faces +Z, its right at -X; metres). Options drop the hands or add extra joints, rename the
// joints, or lay it down on all fours as a quadruped.
#pragma once
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "io/gltf_io.hpp"

namespace aiw::test {

// A closed capsule around the segment a -> b (outward-facing).
inline TriMesh capsule(const glm::dvec3& a, const glm::dvec3& b, double r, int slices = 16, int rings = 6) {
  const double pi = 3.14159265358979323846;
  const glm::dvec3 axis = glm::normalize(b - a);
  const glm::dvec3 ref = std::abs(axis.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(axis, ref)), v = glm::cross(axis, u);
  TriMesh m;
  // Rings from the a pole (k = 0) to the b pole (k = 2 * rings), hemispheres at both ends.
  std::vector<std::vector<uint32_t>> ring_index;
  m.positions.push_back(glm::vec3(a - axis * r));
  for (int k = 1; k < 2 * rings; ++k) {
    const bool first_half = k <= rings;
    const double t = first_half ? double(k) / rings : double(k - rings) / rings;
    const double phi = first_half ? -pi / 2 + t * pi / 2 : t * pi / 2;
    const glm::dvec3 c = (first_half ? a : b) + axis * (r * std::sin(phi));
    std::vector<uint32_t> ring;
    for (int s = 0; s < slices; ++s) {
      const double th = 2 * pi * s / slices;
      ring.push_back(uint32_t(m.positions.size()));
      m.positions.push_back(glm::vec3(c + (u * std::cos(th) + v * std::sin(th)) * (r * std::cos(phi))));
    }
    ring_index.push_back(ring);
  }
  const uint32_t top = uint32_t(m.positions.size());
  m.positions.push_back(glm::vec3(b + axis * r));
  for (int s = 0; s < slices; ++s) m.triangles.push_back({0, ring_index[0][(s + 1) % slices], ring_index[0][s]});
  for (size_t k = 0; k + 1 < ring_index.size(); ++k)
    for (int s = 0; s < slices; ++s) {
      const uint32_t p0 = ring_index[k][s], p1 = ring_index[k][(s + 1) % slices], q0 = ring_index[k + 1][s],
                     q1 = ring_index[k + 1][(s + 1) % slices];
      m.triangles.push_back({p0, p1, q1});
      m.triangles.push_back({p0, q1, q0});
    }
  const auto& last = ring_index.back();
  for (int s = 0; s < slices; ++s) m.triangles.push_back({top, last[s], last[(s + 1) % slices]});
  return m;
}

struct HumanoidOptions {
  bool hands = true;          // hand joints and hand capsules
  bool extra_joints = false;  // a root below the hips and twist joints in the upper arms
  bool anonymous = false;     // joints named j0, j1, ... (only the hierarchy can tell them)
  bool quadruped = false;     // on all fours: spine horizontal, four legs down
};

struct HumanoidJoint {
  std::string name;
  std::string parent;
  glm::dvec3 p;
};

// The skeleton (mixamo names) and, per joint, the capsule radius of the piece to its child.
inline std::vector<HumanoidJoint> humanoid_joints(const HumanoidOptions& o) {
  std::vector<HumanoidJoint> j;
  if (o.extra_joints) j.push_back({"Root", "", {0, 0, 0}});
  j.push_back({"Hips", o.extra_joints ? "Root" : "", {0, 1.00, 0}});
  j.push_back({"Spine", "Hips", {0, 1.15, 0}});
  j.push_back({"Spine1", "Spine", {0, 1.32, 0}});
  j.push_back({"Neck", "Spine1", {0, 1.50, 0}});
  j.push_back({"Head", "Neck", {0, 1.60, 0}});
  for (int s = 0; s < 2; ++s) {
    const std::string S = s == 0 ? "Right" : "Left";
    const double x = s == 0 ? -1.0 : 1.0;
    j.push_back({S + "Shoulder", "Spine1", {x * 0.05, 1.44, 0}});
    j.push_back({S + "Arm", S + "Shoulder", {x * 0.20, 1.44, 0}});
    if (o.extra_joints) j.push_back({S + "ArmTwist", S + "Arm", {x * 0.34, 1.44, 0}});
    j.push_back({S + "ForeArm", S + "Arm", {x * 0.48, 1.44, 0}});
    if (o.hands) j.push_back({S + "Hand", S + "ForeArm", {x * 0.72, 1.44, 0}});
    j.push_back({S + "UpLeg", "Hips", {x * 0.10, 0.95, 0}});
    j.push_back({S + "Leg", S + "UpLeg", {x * 0.10, 0.52, 0}});
    j.push_back({S + "Foot", S + "Leg", {x * 0.10, 0.09, 0}});
    j.push_back({S + "ToeBase", S + "Foot", {x * 0.10, 0.03, 0.13}});
  }
  if (o.quadruped) {  // on all fours: the spine runs forward along +Z, the arms are front legs
    for (auto& jt : j) {
      const bool front = jt.name.find("Arm") != std::string::npos || jt.name.find("Hand") != std::string::npos ||
                         jt.name.find("Shoulder") != std::string::npos;
      const double x = jt.p.x;
      if (jt.name == "Spine")
        jt.p = {0, 0.95, 0.18};
      else if (jt.name == "Spine1")
        jt.p = {0, 0.95, 0.36};
      else if (jt.name == "Neck")
        jt.p = {0, 1.0, 0.54};
      else if (jt.name == "Head")
        jt.p = {0, 1.05, 0.64};
      else if (jt.name.find("Shoulder") != std::string::npos)
        jt.p = {x, 0.95, 0.36};
      else if (front && jt.name.find("Twist") == std::string::npos && jt.name.find("Fore") == std::string::npos &&
               jt.name.find("Hand") == std::string::npos)
        jt.p = {x * 0.7, 0.90, 0.36};
      else if (jt.name.find("ForeArm") != std::string::npos)
        jt.p = {x * 0.2, 0.50, 0.36};
      else if (jt.name.find("Hand") != std::string::npos)
        jt.p = {x * 0.14, 0.10, 0.36};
      else if (jt.name.find("Twist") != std::string::npos)
        jt.p = {x * 0.25, 0.70, 0.36};
    }
  }
  return j;
}

// The capsule body over the skeleton.
inline TriMesh humanoid_skin(const std::vector<HumanoidJoint>& joints, const HumanoidOptions& o) {
  std::map<std::string, glm::dvec3> p;
  for (const auto& jt : joints) p[jt.name] = jt.p;
  TriMesh m;
  auto add = [&](const std::string& a, const std::string& b, double r) {
    if (p.count(a) && p.count(b)) m.append(capsule(p[a], p[b], r));
  };
  add("Hips", "Spine1", 0.19);
  add("Spine1", "Neck", 0.17);
  add("Neck", "Head", 0.08);
  m.append(capsule(p["Head"] + (o.quadruped ? glm::dvec3(0, 0, 0.06) : glm::dvec3(0, 0.06, 0)),
                   p["Head"] + (o.quadruped ? glm::dvec3(0, 0, 0.16) : glm::dvec3(0, 0.16, 0)), 0.13));
  for (const char* S : {"Right", "Left"}) {
    const std::string s = S;
    add(s + "Shoulder", s + "Arm", 0.09);
    add(s + "Arm", s + "ForeArm", 0.09);
    if (o.hands) {
      add(s + "ForeArm", s + "Hand", 0.075);
      const glm::dvec3 d = glm::normalize(p[s + "Hand"] - p[s + "ForeArm"]);
      m.append(capsule(p[s + "Hand"], p[s + "Hand"] + d * 0.14, 0.06));
    } else {
      const glm::dvec3 d = glm::normalize(p[s + "ForeArm"] - p[s + "Arm"]);
      m.append(capsule(p[s + "ForeArm"], p[s + "ForeArm"] + d * 0.22, 0.075));
    }
    add(s + "UpLeg", s + "Leg", 0.12);
    add(s + "Leg", s + "Foot", 0.10);
    m.append(capsule(p[s + "Foot"] + glm::dvec3(0, 0, -0.03), p[s + "ToeBase"] + glm::dvec3(0, 0, 0.06), 0.075));
  }
  return m;
}

// The document: one skin over the skeleton (bind pose = rest pose, no rotations), one primitive.
inline GltfDocument humanoid_document(const HumanoidOptions& o = {}) {
  const std::vector<HumanoidJoint> joints = humanoid_joints(o);
  GltfDocument doc;
  doc.path = "capsule_humanoid.glb";
  Skin skin;
  skin.index = 0;
  std::map<std::string, int> index;
  for (size_t k = 0; k < joints.size(); ++k) index[joints[k].name] = int(k);
  for (size_t k = 0; k < joints.size(); ++k) {
    SkinJoint sj;
    sj.node = int(k);
    sj.name = o.anonymous ? "j" + std::to_string(k) : joints[k].name;
    sj.parent = joints[k].parent.empty() ? -1 : index[joints[k].parent];
    sj.rest_world = glm::translate(glm::dmat4(1.0), joints[k].p);
    sj.inverse_bind = glm::inverse(sj.rest_world);
    skin.joints.push_back(sj);
  }
  doc.skins.push_back(skin);
  const TriMesh body = humanoid_skin(joints, o);
  SkinnedPrimitive prim;
  prim.skin = 0;
  prim.positions = body.positions;
  prim.triangles = body.triangles;
  doc.primitives.push_back(prim);
  return doc;
}

}  // namespace aiw::test
