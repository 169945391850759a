// The rig classes of real game characters (issue #11), each as a small synthetic character bound end to end
// with the defaults: an accessory in its own skin, feet under IK controllers parented to the root, a thin tail
// whose joints lie outside its mesh, broken stored weights. Each test asserts that the part's vertices go to the
// joint an artist would give them (their dominant joint).
#include <catch2/catch.hpp>
#include <functional>
#include <map>

#include "io/gltf_io.hpp"
#include "pipeline/chain_weights.hpp"
#include "pipeline/skin_groups.hpp"
#include "test_characters.hpp"
#include "test_util.hpp"

using namespace aiw;
using aiw::test::box_part;
using aiw::test::Character;

namespace {

// Binds `c` with the defaults at a test resolution (plus `args`) and loads the result; the output must exist.
GltfDocument bind_character(const Character& c, const test::TempDir& dir, const std::string& args = "",
                            std::string* output = nullptr) {
  const auto in = dir / "in.gltf", out = dir / "out.glb";
  c.write(in);
  const test::CommandResult r =
      test::run_aiw("bind " + test::shell_quote(in.string()) + " -o " + test::shell_quote(out.string()) +
                    " --resolution 64 --device cpu " + args);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  if (output) *output = r.output;
  return load_gltf(out.string());
}

std::string dominant(const GltfDocument& doc, size_t prim, size_t v) {
  const SkinnedPrimitive& p = doc.primitives[prim];
  int best = 0;
  for (int k = 1; k < 8; ++k)
    if (p.original_weights[v][k] > p.original_weights[v][best]) best = k;
  return doc.skins[size_t(p.skin)].joints[p.original_joints[v][best]].name;
}

// How many vertices of part `prim` for which `where` holds have each dominant joint.
std::map<std::string, int> dominant_counts(const GltfDocument& doc, size_t prim,
                                           const std::function<bool(const glm::vec3&)>& where) {
  std::map<std::string, int> n;
  for (size_t v = 0; v < doc.primitives[prim].positions.size(); ++v)
    if (where(doc.primitives[prim].positions[v])) ++n[dominant(doc, prim, v)];
  return n;
}

// A column body (root, spine, head, a tip above the head) and a helmet floating above it in its own skin,
// which lists only spine and head and contains no joint.
Character helmet_character() {
  Character c;
  const int arm = c.add("Armature", -1, {0, 0, 0});
  const int root = c.add("root", arm, {0, 0.5, 0});
  const int spine = c.add("spine", root, {0, 3, 0});
  const int head = c.add("head", spine, {0, 6, 0});
  c.add("head_end", head, {0, 8, 0});
  c.skins = {{root, spine, head}, {spine, head}};
  c.parts = {box_part({-1, 0, -1}, {1, 8, 1}, 6, 0), box_part({-1.4f, 8.3f, -1.4f}, {1.4f, 9.5f, 1.4f}, 4, 1)};
  return c;
}

}  // namespace

TEST_CASE("rigs: a detached helmet in its own skin with no joint follows the head", "[rigs]") {
  test::TempDir dir("aiw-rigs");
  const GltfDocument doc = bind_character(helmet_character(), dir);
  const auto helmet = dominant_counts(doc, 1, [](const glm::vec3&) { return true; });
  CHECK(helmet == std::map<std::string, int>{{"head", int(doc.primitives[1].positions.size())}});
  // the helmet's JOINTS_0 index its own skin's joints (spine = 0, head = 1)
  CHECK(doc.primitives[1].original_joints[0][0] == 1);
  CHECK(dominant_counts(doc, 0, [](const glm::vec3& p) { return p.y > 7; }).size() == 1);
  CHECK(dominant_counts(doc, 0, [](const glm::vec3& p) { return p.y > 7; }).count("head") == 1);
  CHECK(dominant_counts(doc, 0, [](const glm::vec3& p) { return p.y < 1; }).count("root") == 1);
}

TEST_CASE("rigs: stored NaN weights do not stop a bind, and compare skips them in the reference", "[rigs]") {
  test::TempDir dir("aiw-rigs");
  Character c = helmet_character();
  c.parts[0].stored_weight = NAN;
  std::string output;
  const GltfDocument doc = bind_character(c, dir, "", &output);
  CHECK(output.find("with a NaN or infinite weight") != std::string::npos);
  CHECK(doc.primitives[0].invalid_original_rows() == 0);
  CHECK(dominant_counts(doc, 0, [](const glm::vec3& p) { return p.y > 7; }).count("head") == 1);
  const test::CommandResult r = test::run_aiw("compare " + test::shell_quote((dir / "in.gltf").string()) + " " +
                                              test::shell_quote((dir / "out.glb").string()));
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("skipped             " + std::to_string(doc.primitives[0].positions.size())) !=
        std::string::npos);
}

TEST_CASE("rigs: feet hanging under IK controllers parented to the root: the lower leg keeps the shin", "[rigs]") {
  // A zig-zag leg (hip -> knee forward -> ankle back), the lower leg's bone ending at a tip node at the ankle;
  // the foot bone hangs under an IK controller at the heel that is a child of the armature, not of the leg.
  Character c;
  const int arm = c.add("Armature", -1, {0, 0, 0});
  const int body = c.add("Body", arm, {0, 7.6, 0.5});
  const int leg = c.add("Leg", body, {0, 7, 0.5});
  const int lower = c.add("LowerLeg", leg, {0, 4, 1});
  c.add("LowerLeg_end", lower, {0, 1, -0.3});
  const int pole = c.add("PoleTarget", body, {0, 4, 6});
  const int ik = c.add("IKLeg", arm, {0, 0.4, -0.9});
  const int foot = c.add("Foot", ik, {0, 0.4, 0});
  c.add("Foot_end", foot, {0, 0.4, 2.8});
  c.skins = {{body, leg, lower, pole, ik, foot}};
  c.parts = {box_part({-0.6f, 4, -0.5f}, {0.6f, 8, 1.5f}, 6, 0), box_part({-0.6f, 0.8f, -1}, {0.6f, 4.2f, 1.5f}, 6, 0),
             box_part({-0.6f, 0, -1.1f}, {0.6f, 0.8f, 3}, 6, 0)};
  test::TempDir dir("aiw-rigs");
  const GltfDocument doc = bind_character(c, dir);
  const auto shin = dominant_counts(doc, 1, [](const glm::vec3& p) { return p.y > 1.4 && p.y < 3.5; });
  CHECK(shin == std::map<std::string, int>{{"LowerLeg", shin.empty() ? -1 : shin.begin()->second}});
  const auto toes = dominant_counts(doc, 2, [](const glm::vec3& p) { return p.z > 1; });
  CHECK(toes == std::map<std::string, int>{{"Foot", toes.empty() ? -1 : toes.begin()->second}});
}

TEST_CASE("rigs: a thin tail whose joints lie outside its mesh is weighted to its own joints", "[rigs]") {
  Character c;
  const int hips = c.add("Hips", -1, {0, 1, 0});
  const int chest = c.add("Chest", hips, {0, 1, 2.5});
  c.add("Chest_end", chest, {0, 1, 3.5});
  const int t1 = c.add("Tail1", hips, {0, 1.35, -1.5});
  const int t2 = c.add("Tail2", t1, {0, 1.35, -2.8});
  const int t3 = c.add("Tail3", t2, {0, 1.35, -4.1});
  c.add("Tail3_end", t3, {0, 1.35, -5.2});
  c.skins = {{hips, chest, t1, t2, t3}};
  // the tail: 0.2 thick, its joints 0.25 above its top
  c.parts = {box_part({-1, 0, -1}, {1, 2, 3.5f}, 6, 0), box_part({-0.1f, 0.9f, -5.2f}, {0.1f, 1.1f, -0.9f}, 12, 0)};
  test::TempDir dir("aiw-rigs");
  const GltfDocument doc = bind_character(c, dir);
  const auto tip = dominant_counts(doc, 1, [](const glm::vec3& p) { return p.z < -4.4; });
  CHECK(tip == std::map<std::string, int>{{"Tail3", tip.empty() ? -1 : tip.begin()->second}});
  const auto mid = dominant_counts(doc, 1, [](const glm::vec3& p) { return p.z < -2.4 && p.z > -3.2; });
  CHECK(mid == std::map<std::string, int>{{"Tail2", mid.empty() ? -1 : mid.begin()->second}});
}

TEST_CASE("rigs: skins over one skeleton form one group, and a skin whose bind frames differ stays on its own",
          "[rigs]") {
  GltfDocument farmer = load_gltf(test::data_path("rigged/quaternius-MenFarmer/Farmer.glb").string());
  std::vector<SkinGroup> groups = group_skins(farmer, 1.0);
  REQUIRE(groups.size() == 1);
  CHECK(groups[0].skins == std::vector<int>{0, 1, 2, 3});
  CHECK(groups[0].skeleton.joints.size() == farmer.skins[0].joints.size());
  CHECK(groups[0].joint_sets == 1);
  GltfDocument robot = load_gltf(test::data_path("rigged/threejs-RobotExpressive/RobotExpressive.glb").string());
  groups = group_skins(robot, 1.0);
  REQUIRE(groups.size() == 1);
  CHECK(groups[0].skins == std::vector<int>{0, 1});
  // one shared joint bound elsewhere in skin 1: its bind space is not skin 0's
  robot.skins[1].joints[5].inverse_bind[3][0] += 0.5;
  groups = group_skins(robot, 1.0);
  REQUIRE(groups.size() == 2);
  CHECK(groups[1].skins == std::vector<int>{1});
  // the helmet's skin lists a subset of the joints: one group, two joint sets, local indices per skin
  test::TempDir dir("aiw-rigs");
  helmet_character().write(dir / "helmet.gltf");
  const GltfDocument helmet = load_gltf((dir / "helmet.gltf").string());
  groups = group_skins(helmet, 1.0);
  REQUIRE(groups.size() == 1);
  CHECK(groups[0].joint_sets == 2);
  CHECK(groups[0].local[1] == std::vector<int>{-1, 0, 1});
}

TEST_CASE("rigs: between bones far apart in the skeleton the stronger side takes more (chain-boundaries)", "[rigs]") {
  // root -> leg -> shin, root -> foot (a foot hanging under the root, beside the leg's chain)
  Skin s;
  for (const auto& [name, parent] :
       std::vector<std::pair<std::string, int>>{{"root", -1}, {"leg", 0}, {"shin", 1}, {"foot", 0}}) {
    SkinJoint j;
    j.name = name;
    j.parent = parent;
    s.joints.push_back(j);
  }
  const std::vector<std::vector<int>> links = hierarchy_links(s, {1, 2, 3});  // bones: leg, shin, foot
  CHECK(links[0][1] == 1);
  CHECK(links[1][2] == 3);
  CHECK(links[0][2] == 2);
  VertexWeights ankle;  // shin 0.6, foot 0.4: three links apart
  ankle.count = 2;
  ankle.bone = {1, 2};
  ankle.weight = {0.6f, 0.4f};
  VertexWeights knee = ankle;  // leg and shin: parent and child
  knee.bone = {0, 1};
  std::vector<VertexWeights> w = {ankle, knee};
  sharpen_between_chains(w, links, 2.0, 0.1);
  CHECK(w[0].bone[0] == 1);
  CHECK(w[0].weight[0] == Approx(0.36 / 0.52));
  CHECK(w[0].weight[0] + w[0].weight[1] == Approx(1.0f));
  CHECK(w[1].weight[0] == knee.weight[0]);  // neighbours in the skeleton: unchanged
  CHECK(w[1].weight[1] == knee.weight[1]);
}
