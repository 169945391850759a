// The rig classes of real game characters (issue #11), each as a small synthetic character bound end to end
// with the defaults: an accessory in its own skin, feet under IK controllers parented to the root, a thin tail
// whose joints lie outside its mesh, broken stored weights. Each test asserts that the part's vertices go to the
// joint an artist would give them (their dominant joint).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "io/gltf_io.hpp"
#include "pipeline/chain_weights.hpp"
#include "pipeline/end_blends.hpp"
#include "pipeline/path_choice.hpp"
#include "pipeline/skin_groups.hpp"
#include "rig/rig_rules.hpp"
#include "test_characters.hpp"
#include "test_gpu_context.hpp"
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

TEST_CASE("rigs: --candidates K solves every bone when the skins have different joint sets", "[rigs]") {
  // the helmet's skin lists only the root, whose voxels are far from it: the K nearest bones of every helmet
  // voxel are the body's head and spine, none of which the helmet may take
  Character c = helmet_character();
  c.skins[1] = {c.skins[0][0]};
  test::TempDir all_dir("aiw-rigs"), k_dir("aiw-rigs");
  const GltfDocument all = bind_character(c, all_dir, "--max-influences 1 --candidates 0");
  const auto report = k_dir / "report.json";
  const GltfDocument k =
      bind_character(c, k_dir, "--max-influences 1 --candidates 1 --report " + test::shell_quote(report.string()));
  std::ifstream in(report);
  const nlohmann::json r = nlohmann::json::parse(in);
  CHECK_THAT(r["skins"][0]["distance"]["candidates_reason"].get<std::string>(),
             Catch::Contains("different joint sets"));
  REQUIRE(k.primitives.size() == all.primitives.size());
  for (size_t p = 0; p < k.primitives.size(); ++p) {
    CHECK(k.primitives[p].original_joints == all.primitives[p].original_joints);
    CHECK(k.primitives[p].original_weights == all.primitives[p].original_weights);
  }
  CHECK(dominant_counts(k, 1, [](const glm::vec3&) { return true; }) ==
        std::map<std::string, int>{{"root", int(k.primitives[1].positions.size())}});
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

namespace {

// How many vertices of part `prim` for which `where` holds carry any weight of joint `name`.
int influenced_by(const GltfDocument& doc, size_t prim, const std::string& name,
                  const std::function<bool(const glm::vec3&)>& where) {
  const SkinnedPrimitive& p = doc.primitives[prim];
  int n = 0;
  for (size_t v = 0; v < p.positions.size(); ++v) {
    bool any = false;
    for (int k = 0; k < 8; ++k)
      any = any ||
            (p.original_weights[v][k] > 0 && doc.skins[size_t(p.skin)].joints[p.original_joints[v][k]].name == name);
    n += where(p.positions[v]) && any;
  }
  return n;
}

}  // namespace

TEST_CASE("rigs: a head as wide as it is long blends with the neck only, not the chest (end-blends)", "[rigs]") {
  // hips -> chest -> neck -> head (a leaf: no joint below it, its tip at the crown); the neck is short, so the
  // chest's bone ends close below the wide head and Eq. 2 alone leaves the chest a share of the head's sides.
  Character c;
  const int hips = c.add("Hips", -1, {0, 0, 0});
  const int chest = c.add("Chest", hips, {0, 3, 0});
  const int neck = c.add("Neck", chest, {0, 6, 0});
  const int head = c.add("Head", neck, {0, 6.6, 0});
  c.add("Head_end", head, {0, 9.5, 0});
  c.skins = {{hips, chest, neck, head}};
  c.parts = {box_part({-1, 0, -1}, {1, 6.2f, 1}, 8, 0), box_part({-2.5f, 6.2f, -2.5f}, {2.5f, 9.5f, 2.5f}, 8, 0)};
  test::TempDir dir("aiw-rigs");
  const auto above_neck = [](const glm::vec3& p) { return p.y > 6.9; };
  const GltfDocument doc =
      bind_character(c, dir, "--weights eq2 --report " + test::shell_quote((dir / "report.json").string()));
  const auto top = dominant_counts(doc, 1, above_neck);
  CHECK(top == std::map<std::string, int>{{"Head", top.empty() ? -1 : top.begin()->second}});
  CHECK(influenced_by(doc, 1, "Chest", above_neck) == 0);
  std::ifstream rf(dir / "report.json");
  std::map<std::string, size_t> changed;  // the report names the rule's work per joint
  const nlohmann::json report = nlohmann::json::parse(rf);
  INFO(report["skins"][0]["bones"].dump());
  for (const auto& b : report["skins"][0]["bones"])
    changed[b["name"].get<std::string>()] = b["end_blends_vertices"].get<size_t>();
  CHECK(changed["Head"] > 0);
  CHECK(changed["Chest"] == 0);
  test::TempDir off_dir("aiw-rigs");
  const GltfDocument off = bind_character(c, off_dir, "--weights eq2 --disable-rules end-blends");
  CHECK(dominant_counts(off, 1, above_neck) == top);
  CHECK(influenced_by(off, 1, "Chest", above_neck) > 0);  // the rule is what removes the chest from the head
}

TEST_CASE("rigs: end-blends drops a grandparent's tail only at a chain's end, between the chain's own bones",
          "[rigs]") {
  // root -> chest -> neck -> head, root -> arm: bones chest 0, neck 1, head 2, arm 3
  Skin s;
  for (const auto& [name, parent] :
       std::vector<std::pair<std::string, int>>{{"root", -1}, {"chest", 0}, {"neck", 1}, {"head", 2}, {"arm", 0}}) {
    SkinJoint j;
    j.name = name;
    j.parent = parent;
    s.joints.push_back(j);
  }
  auto vertex = [](std::vector<uint16_t> bones, std::vector<float> w) {
    VertexWeights v;
    v.count = int(bones.size());
    for (size_t i = 0; i < bones.size(); ++i) v.bone[i] = bones[i], v.weight[i] = w[i];
    return v;
  };
  std::vector<VertexWeights> w = {
      vertex({2, 1, 0}, {0.5f, 0.3f, 0.2f}),  // head, neck, chest: the chest goes
      vertex({2, 0, 1}, {0.5f, 0.3f, 0.2f}),  // the chest above the neck's share: kept
      vertex({2, 3, 0}, {0.5f, 0.3f, 0.2f}),  // no neck between head and chest: kept
      vertex({1, 2, 0}, {0.5f, 0.3f, 0.2f}),  // the neck has a bone below it: not a chain's end
  };
  const std::vector<VertexWeights> before = w;
  CHECK(blend_two_at_chain_ends(w, s, {1, 2, 3, 4}, 1.0) == std::vector<size_t>{0, 0, 1, 0});  // the tails alone
  REQUIRE(w[0].count == 2);
  CHECK(w[0].bone[0] == 2);
  CHECK(w[0].bone[1] == 1);
  CHECK(w[0].weight[0] == Approx(0.625));
  CHECK(w[0].weight[0] + w[0].weight[1] == Approx(1.0));
  for (size_t i = 1; i < w.size(); ++i) {
    CHECK(w[i].count == 3);
    CHECK(w[i].weight == before[i].weight);
  }
  // with the default sharpness: the head lost a tail, so it is a wide end, and its vertices on its own chain
  // (the first two) are sharpened; the one with the arm's share and the neck's vertex are not
  w = before;
  const double power = RigRules{}.end_power;
  CHECK(blend_two_at_chain_ends(w, s, {1, 2, 3, 4}, power) == std::vector<size_t>{0, 0, 2, 0});
  const double a = std::pow(0.625, power), b = std::pow(0.375, power);
  CHECK(w[0].weight[0] == Approx(a / (a + b)));
  CHECK(w[1].count == 3);
  CHECK(w[1].weight[0] > 0.5f);
  CHECK(w[1].weight[0] + w[1].weight[1] + w[1].weight[2] == Approx(1.0));
  CHECK(w[2].weight == before[2].weight);
  CHECK(w[3].weight == before[3].weight);
}

namespace {

// The mean weight of joint `name` over the vertices of part `prim` for which `where` holds.
double mean_weight(const GltfDocument& doc, size_t prim, const std::string& name,
                   const std::function<bool(const glm::vec3&)>& where) {
  const SkinnedPrimitive& p = doc.primitives[prim];
  double sum = 0;
  int n = 0;
  for (size_t v = 0; v < p.positions.size(); ++v) {
    if (!where(p.positions[v])) continue;
    ++n;
    for (int k = 0; k < 8; ++k)
      if (doc.skins[size_t(p.skin)].joints[p.original_joints[v][k]].name == name) sum += p.original_weights[v][k];
  }
  return n ? sum / n : -1.0;
}

// A head with an open mouth on a neck, one closed surface of 0.25 cubes: the neck column (z -1.5..0, y 0..7.5),
// the upper jaw (z 0..4, y 6..7.5) and the lower jaw (z 0..4, y 4..5), the mouth between them. Neck bone up the
// column to the head joint at the jaw's hinge; the head bone runs forward through the upper jaw.
Character open_mouth_character() {
  Character c;
  const int neck = c.add("Neck", -1, {0, 1, -0.75});
  const int head = c.add("Head", neck, {0, 4.5, -0.75});
  c.add("Head_end", head, {0, 6.75, 3.6});
  c.skins = {{neck, head}};
  const float cell = 0.25f;
  c.parts = {test::cells_part(
      {-1, 0, -1.5f}, cell, {8, 30, 22},
      [&](int, int y, int z) {
        const float py = (float(y) + 0.5f) * cell, pz = -1.5f + (float(z) + 0.5f) * cell;
        return pz < 0 || py > 6 || py < 5;
      },
      0)};
  return c;
}

}  // namespace

TEST_CASE("rigs: a lower jaw behind an open mouth, which cannot see the head bone, blends with the neck (visibility)",
          "[rigs]") {
  // Blender's bone heat gives a vertex no heat from a nearest bone it cannot see: the jaw's underside faces away
  // from the head bone across the mouth, which it would take by facing, and takes its weights from where it
  // joins the neck instead (the artists' open-mouthed dinosaurs: about half neck on the lower jaw).
  test::TempDir dir("aiw-rigs");
  const auto front_jaw = [](const glm::vec3& p) { return p.z > 2.5f && p.y < 5.1f; };
  const GltfDocument seen = bind_character(open_mouth_character(), dir);
  const GltfDocument plain = bind_character(open_mouth_character(), dir, "--visibility off");
  const double with = mean_weight(seen, 0, "Neck", front_jaw), without = mean_weight(plain, 0, "Neck", front_jaw);
  INFO("Neck weight on the front of the lower jaw: visibility on " << with << ", off " << without);
  CHECK(with > 0.7);
  CHECK(with > without + 0.08);
  // the upper jaw sees the head bone and keeps it
  CHECK(mean_weight(seen, 0, "Head", [](const glm::vec3& p) { return p.z > 2.5f && p.y > 5.9f; }) > 0.95);
}

TEST_CASE("rigs: --device auto sizes the grid of skins bound together, not of an accessory's skin alone",
          "[rigs][path][gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  REQUIRE(ctx->info().type == "CPU");  // the tests' device is lavapipe
  // at 640 the helmet's own box would be a grid of 111 M voxels (past every bone's 32 Mi crossover); bound
  // together with the body, on the body's grid, it is 23 M: the CPU reference
  test::TempDir dir("aiw-rigs");
  helmet_character().write(dir / "helmet.gltf");
  const GltfDocument helmet = load_gltf((dir / "helmet.gltf").string());
  const PathChoice path = choose_path(helmet, 640, ctx, false);
  CHECK_FALSE(path.gpu);
  CHECK_THAT(path.reason, Catch::Contains("the grid has 22.9 M voxels"));
}
