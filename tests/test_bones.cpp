// Tests of the skeleton-to-bones rules (docs/method.md, "Bones from a glTF skeleton (GVB mode)") and of the bind-pose
// repair.
#include <catch2/catch.hpp>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>

#include "rig/bind_pose.hpp"
#include "rig/bones.hpp"

using namespace aiw;

namespace {

// A chain root -> mid -> tip -> tip_end plus an IK target under root, along +y, 1 unit apart.
Skin chain_skin() {
  Skin s;
  s.name = "test";
  const char* names[] = {"root", "mid", "tip", "tip_end", "arm_IK_target"};
  const int parents[] = {-1, 0, 1, 2, 0};
  for (int j = 0; j < 5; ++j) {
    SkinJoint sj;
    sj.name = names[j];
    sj.parent = parents[j];
    const glm::dvec3 p = j < 4 ? glm::dvec3(0, j, 0) : glm::dvec3(5, 0, 0);
    sj.rest_world = glm::translate(glm::dmat4(1.0), p);
    sj.inverse_bind = glm::inverse(sj.rest_world);
    s.joints.push_back(sj);
  }
  return s;
}

BindPose pose_of(const Skin& s) {
  BindPose p;
  for (const auto& j : s.joints)
    p.position.push_back(glm::dvec3(j.rest_world[3])), p.bind_world.push_back(j.rest_world);
  return p;
}

// A skin whose traversable voxels are the unit cubes (voxel width 1) centred on the integer points where `inside`
// holds.
SkinQuery query(std::function<bool(const glm::dvec3&)> inside) {
  SkinQuery q;
  auto cell = [inside](const glm::dvec3& p) { return inside(glm::round(p)); };
  q.inside = cell;
  q.crosses = [cell](const std::vector<Segment>& segs) {
    for (const Segment& s : segs)
      for (int k = 0; k <= 80; ++k)
        if (cell(s.a + (s.b - s.a) * (k / 80.0))) return true;
    return false;
  };
  q.nearest = [inside](const glm::dvec3& p, double max_distance, glm::dvec3& centre) {
    double best = max_distance;
    bool found = false;
    const glm::dvec3 c = glm::round(p);
    for (int z = -12; z <= 12; ++z)
      for (int y = -12; y <= 12; ++y)
        for (int x = -12; x <= 12; ++x) {
          const glm::dvec3 v = c + glm::dvec3(x, y, z);
          if (inside(v) && glm::length(v - p) <= best) best = glm::length(v - p), centre = v, found = true;
        }
    return found;
  };
  q.voxel = 1.0;
  q.step = 0.1;
  q.max_length = 100;
  return q;
}

JointRules no_rules() {
  JointRules r;
  disable_rig_rules(r.rules, {"all"});
  return r;
}

}  // namespace

TEST_CASE("bones: globs match case-insensitively with * and ?", "[bones]") {
  CHECK(glob_match("*hand*", "LeftHandIndex1"));
  CHECK(glob_match("leg_?", "LEG_L"));
  CHECK_FALSE(glob_match("leg_?", "leg_LL"));
  CHECK(glob_match("*", ""));
  CHECK_FALSE(glob_match("arm", "forearm"));
}

TEST_CASE("bones: end markers and IK targets get no weight, segments run to children", "[bones]") {
  const Skin s = chain_skin();
  auto inside = [](const glm::dvec3& p) { return std::abs(p.x) < 0.5 && p.y > -0.5 && p.y < 10; };
  const SkeletonBones b = build_bones(s, pose_of(s), no_rules(), query(inside));
  CHECK(b.role[0] == JointRole::Bone);
  CHECK(b.role[2] == JointRole::Bone);
  CHECK(b.role[3] == JointRole::EndMarker);
  CHECK(b.role[4] == JointRole::IkTarget);
  REQUIRE(b.segments[0].size() == 1);  // the IK target marks nothing
  CHECK(b.segments[0][0].b.y == Approx(1.0));
  REQUIRE(b.segments[2].size() == 1);  // tip -> tip_end
  CHECK(b.segments[2][0].b.y == Approx(3.0));
}

TEST_CASE("bones: a leaf joint continues its parent's direction to the skin's end", "[bones]") {
  Skin s = chain_skin();
  s.joints.resize(3);  // root -> mid -> tip, tip is a leaf
  auto inside = [](const glm::dvec3& p) { return std::abs(p.x) < 0.5 && p.y > -0.5 && p.y < 4.95; };
  const SkeletonBones b = build_bones(s, pose_of(s), no_rules(), query(inside));
  REQUIRE(b.segments[2].size() == 1);
  CHECK(b.segments[2][0].a.y == Approx(2.0));
  CHECK(b.segments[2][0].b.y == Approx(4.5).margin(0.11));  // the end of the last traversable cell
  CHECK(b.rule[2] == "parent direction");
}

TEST_CASE("bones: a leaf outside the skin gets no weight, and include and exclude override", "[bones]") {
  Skin s = chain_skin();
  s.joints.resize(3);
  auto inside = [](const glm::dvec3& p) { return p.y < 1.5; };
  SkeletonBones b = build_bones(s, pose_of(s), no_rules(), query(inside));
  CHECK(b.role[2] == JointRole::LeafOutsideSkin);
  JointRules rules = no_rules();
  rules.include = {"TIP"};
  rules.exclude = {"ro*"};
  b = build_bones(s, pose_of(s), rules, query(inside));
  CHECK(b.role[2] == JointRole::Bone);
  CHECK(b.role[0] == JointRole::Excluded);
}

TEST_CASE("bind pose: a placeholder inverse bind matrix is detected and repaired", "[bones]") {
  Skin s = chain_skin();
  s.joints[2].inverse_bind = glm::scale(glm::dmat4(1.0), glm::dvec3(100.0));  // puts 'tip' at the origin
  std::vector<std::string> warnings;
  const BindPose p = joint_bind_positions(s, 4.0, warnings);
  REQUIRE(p.repaired.size() == 1);
  CHECK(p.repaired[0] == 2);
  CHECK(p.position[2].y == Approx(2.0));
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("tip") != std::string::npos);
}

TEST_CASE("bind pose: consistent inverse bind matrices are kept as they are", "[bones]") {
  Skin s = chain_skin();
  // a rig whose bind space differs from its rest world by a common transform
  const glm::dmat4 m = glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(0, 0, 1));
  for (auto& j : s.joints) j.inverse_bind = glm::inverse(m * j.rest_world);
  std::vector<std::string> warnings;
  const BindPose p = joint_bind_positions(s, 4.0, warnings);
  CHECK(p.repaired.empty());
  CHECK(warnings.empty());
  CHECK(glm::length(p.position[1] - glm::dvec3(m * glm::dvec4(0, 1, 0, 1))) < 1e-9);
}

TEST_CASE("bind pose: a consistent matrix that disagrees with a posed rest pose is trusted (trust-bind-matrices)",
          "[bones]") {
  Skin s = chain_skin();
  // the file's rest pose has 'tip' moved (an animation frame), its inverse bind matrix is a real one
  s.joints[2].rest_world = glm::translate(glm::dmat4(1.0), glm::dvec3(1.5, 2, 0));
  std::vector<std::string> warnings;
  BindPose p = joint_bind_positions(s, 4.0, warnings);
  CHECK(p.repaired.empty());
  CHECK(p.position[2].x == Approx(0.0));
  p = joint_bind_positions(s, 4.0, warnings, false);  // the rule off: every disagreement is "repaired"
  REQUIRE(p.repaired.size() == 1);
  CHECK(p.position[2].x == Approx(1.5));
}

namespace {

// A bar of voxels along +y: centres (0, 1..9, 0).
bool bar(const glm::dvec3& p) { return std::abs(p.x) < 1 && std::abs(p.z) < 1 && p.y > 0 && p.y < 10; }

SkinJoint joint_at(const std::string& name, int parent, const glm::dvec3& p) {
  SkinJoint j;
  j.name = name;
  j.parent = parent;
  j.rest_world = glm::translate(glm::dmat4(1.0), p);
  j.inverse_bind = glm::inverse(j.rest_world);
  return j;
}

TipNode tip_at(const glm::dvec3& offset) {
  TipNode t;
  t.name = "tip";
  t.local = glm::translate(glm::dmat4(1.0), offset);
  return t;
}

}  // namespace

TEST_CASE("bones: a joint without child joints ends at its tip nodes (tip-nodes)", "[bones]") {
  Skin s;
  s.joints = {joint_at("upper", -1, {0, 1, 0}), joint_at("lower", 0, {0, 5, 0})};
  s.joints[1].tips = {tip_at({0, 2, 0})};
  // the parent direction would run on to y = 10; the tip says the bone ends at y = 7
  JointRules rules;
  rules.rules.bone_axis = false;
  SkeletonBones b = build_bones(s, pose_of(s), rules, query(bar));
  REQUIRE(b.segments[1].size() == 1);
  CHECK(b.segments[1][0].b.y == Approx(7.0));
  CHECK(b.rule[1] == "tip-nodes");
  rules.rules.tip_nodes = false;
  b = build_bones(s, pose_of(s), rules, query(bar));
  CHECK(b.segments[1][0].b.y > 9);
  CHECK(b.rule[1] == "parent direction");
}

TEST_CASE("bones: joints far outside the skin get no weight, near ones take the nearest voxel", "[bones]") {
  Skin s;
  // a hub 6 units beside the bar (bone lengths 4 and 4: the limit is 2), a chain inside it, a toe just outside
  s.joints = {joint_at("hub", -1, {7, 1, 0}), joint_at("a", 0, {0, 1, 0}), joint_at("b", 1, {0, 5, 0}),
              joint_at("toe", 2, {0, 10.6, 0})};
  s.joints[2].tips = {tip_at({0, 4, 0})};
  s.joints[3].tips = {tip_at({0, 4, 0})};
  JointRules rules;
  rules.rules.bone_axis = false;
  const SkeletonBones b = build_bones(s, pose_of(s), rules, query(bar));
  CHECK(b.median_bone_length == Approx(4.0));
  CHECK(b.role[0] == JointRole::FarOutside);
  CHECK(b.rule[0].find("far-joints") == 0);
  CHECK(b.role[1] == JointRole::Bone);
  CHECK(b.role[3] == JointRole::Bone);  // 1.6 from the bar's last voxel, its tip segment outside the bar
  CHECK(b.rule[3].find("near-joints") != std::string::npos);
  REQUIRE(b.segments[3].size() == 1);
  CHECK(b.segments[3][0].a.y == Approx(9.0));
  // with both rules off, the hub takes weight and the toe is a leaf outside the skin
  rules.rules.far_joints = rules.rules.near_joints = false;
  const SkeletonBones off = build_bones(s, pose_of(s), rules, query(bar));
  CHECK(off.role[0] == JointRole::Bone);
  CHECK(off.role[3] == JointRole::LeafOutsideSkin);
}

TEST_CASE("bones: the file's bone axis is found and extends joints with no child along it (bone-axis)", "[bones]") {
  // frames rotated so that their local +Y points along the bone (world +y here: identity frames), except a
  // foot hanging under a controller beside the leg: its child lies along world +x
  Skin s;
  s.joints = {joint_at("hip", -1, {0, 1, 0}), joint_at("knee", 0, {0, 3, 0}), joint_at("shin", 1, {0, 5, 0}),
              joint_at("ctrl", -1, {0, 8, 0}), joint_at("foot", 3, {0.5, 8, 0})};
  s.joints[2].tips = {tip_at({0, 1, 0})};
  s.joints[3].tips = {tip_at({-0.5, 0, 0})};  // two child nodes: not counted for the axis
  s.joints[4].tips = {tip_at({0, 1, 0})};
  const SkeletonBones b = build_bones(s, pose_of(s), {}, query(bar));
  CHECK(b.axis.joints == 4);
  CHECK(b.axis.found);
  CHECK(b.axis.name() == "+Y");
  // no child node of 'ctrl' lies along its axis: its axis ray runs up the bar to its end ('foot' is within a
  // voxel of the ray's start and so does not stop it)
  REQUIRE(!b.segments[3].empty());
  CHECK(b.rule[3].find("bone-axis +Y") != std::string::npos);
  CHECK(b.segments[3].back().b.y > 9);
  // 'hip' -> 'knee' lies along the axis: no extra ray
  CHECK(b.rule[0] == "child joints");
  // with fewer than 3 joints of one child, or no agreement, there is no axis
  std::vector<glm::dmat4> frames(3, glm::dmat4(1.0));
  CHECK_FALSE(detect_bone_axis(frames, {{glm::dvec3(0, 1, 0)}, {glm::dvec3(0, 1, 0)}, {}}).found);
  CHECK_FALSE(detect_bone_axis(frames, {{glm::dvec3(0, 1, 0)}, {glm::dvec3(0, 1, 0)}, {glm::dvec3(1, 0, 0)}}).found);
  CHECK(detect_bone_axis(frames, {{glm::dvec3(0, -1, 0)}, {glm::dvec3(0, -2, 0)}, {glm::dvec3(0, -1, 0)}}).name() ==
        "-Y");
}

TEST_CASE("bones: a joint with a child along the bone axis is the segment to it (axis-children)", "[bones]") {
  // a spine up the bar with a side child (an arm off to +x) and a child along the axis (the neck): the spine's
  // bone is its tail, the neck; the arm hangs from its side (frames: identity, so the axis is +Y)
  Skin s;
  s.joints = {joint_at("spine", -1, {0, 1, 0}), joint_at("neck", 0, {0, 5, 0}), joint_at("arm", 0, {0.9, 3, 0}),
              joint_at("head", 1, {0, 7, 0})};
  s.joints[2].tips = {tip_at({0, 1, 0})};
  s.joints[3].tips = {tip_at({0, 2, 0})};
  JointRules rules;
  const SkeletonBones b = build_bones(s, pose_of(s), rules, query(bar));
  REQUIRE(b.axis.found);
  REQUIRE(b.segments[0].size() == 1);
  CHECK(b.segments[0][0].b == glm::dvec3(0, 5, 0));
  CHECK(b.rule[0] == "child joints along the bone axis (axis-children)");
  CHECK(b.rule[1] == "child joints");  // its one child lies along the axis: nothing dropped
  rules.rules.axis_children = false;
  const SkeletonBones all = build_bones(s, pose_of(s), rules, query(bar));
  CHECK(all.segments[0].size() == 2);
  CHECK(all.rule[0] == "child joints");
}

TEST_CASE("rig rules: --disable-rules names are checked", "[bones]") {
  RigRules r;
  disable_rig_rules(r, {"tip-nodes", "bone-axis", "axis-children"});
  CHECK_FALSE(r.axis_children);
  CHECK_FALSE(r.tip_nodes);
  CHECK_FALSE(r.bone_axis);
  CHECK(r.far_joints);
  CHECK_THROWS(disable_rig_rules(r, {"tips"}));
  disable_rig_rules(r, {"all"});
  CHECK_FALSE(r.trust_bind_matrices);
}
