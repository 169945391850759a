// The anatomy fit (docs/anatomy-fit.md): joint presets and the hierarchy fallback, the template, the fit
// of a synthetic capsule humanoid, partial and padded skeletons, refusals, and `--anatomy auto`.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "anatomy/fit.hpp"
#include "anatomy/fit_character.hpp"
#include "anatomy/template.hpp"
#include "anatomy/template_catalog.hpp"
#include "core/error.hpp"
#include "io/anatomy_manifest.hpp"
#include "io/beta_full_body.hpp"
#include "io/beta_presets.hpp"
#include "io/obj_io.hpp"
#include "pipeline/skin_groups.hpp"
#include "rig/humanoid.hpp"
#include "rig/joint_map.hpp"
#include "test_humanoid.hpp"
#include "test_util.hpp"

using namespace aiw;
using namespace aiw::test;

namespace {

FitResult fit(const GltfDocument& doc, int resolution = 64, RigOptions rig = {}) {
  Progress quiet(false);
  FitOptions o;
  o.resolution = resolution;
  o.rig = rig;
  return fit_anatomy(doc, o, quiet);
}

const FitMesh* bone(const FitResult& r, const std::string& name) {
  for (const auto& m : r.meshes)
    if (m.bone && m.path == "bones/" + name + ".obj") return &m;
  return nullptr;
}

glm::dvec3 centroid(const TriMesh& m) {
  glm::dvec3 c(0.0);
  for (const auto& v : m.positions) c += glm::dvec3(v);
  return c / double(m.positions.size());
}

// Distance from p to the segment a -> b.
double to_segment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = b - a;
  const double t = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0, 1.0);
  return glm::length(p - (a + d * t));
}

std::string what(const std::function<void()>& f, ErrorKind kind) {
  try {
    f();
  } catch (const Error& e) {
    CHECK(e.kind() == kind);
    return e.what();
  }
  FAIL("no aiw::Error was thrown");
  return "";
}

}  // namespace

TEST_CASE("the template ships every catalog part, its skeleton and the credit line, and stays small", "[anatomy-fit]") {
  const TemplateSkeleton t = load_template(default_template_dir());
  CHECK(t.parts.size() == template_catalog().size());
  size_t bytes = 0, triangles = 0;
  for (const auto& e : fs::recursive_directory_iterator(default_template_dir()))
    if (e.is_regular_file()) bytes += e.file_size();
  for (const auto& p : t.parts) triangles += p.mesh.triangles.size();
  CHECK(bytes < 3u * 1024 * 1024);
  CHECK(triangles > 30000);
  for (const char* j :
       {"hip_r", "knee_l", "ankle_r", "gh_l", "elbow_r", "wrist_l", "sc_r", "ac_l", "neck_base", "head", "t12"})
    CHECK(t.joints.count(j) == 1);
  // The skeleton is anatomically ordered: hips below the shoulders, knees below the hips, right at -X.
  CHECK(t.joint("knee_r").z < t.joint("hip_r").z);
  CHECK(t.joint("hip_r").z < t.joint("gh_r").z);
  CHECK(t.joint("gh_r").x < 0);
  CHECK(t.joint("sc_r").x > t.joint("ac_r").x);
  const std::string readme = read_file(fs::path(default_template_dir()) / "README.md");
  CHECK(readme.find("BodyParts3D, (c) The Database Center for Life Science licensed under CC Attribution-Share Alike "
                    "2.1 Japan") != std::string::npos);
  CHECK(fs::exists(fs::path(default_template_dir()) / "LICENSE"));
}

TEST_CASE("the full-body preset keeps Table 1 and has a row for every template muscle", "[anatomy-fit]") {
  const BetaPreset* p = find_beta_preset("full-body");
  REQUIRE(p);
  auto beta = [&](const std::string& bone, const std::string& muscle) {
    size_t b = 0, m = 0;
    while (b < p->bones.size() && p->bones[b] != bone) ++b;
    while (m < p->muscles.size() && p->muscles[m] != muscle) ++m;
    REQUIRE(b < p->bones.size());
    REQUIRE(m < p->muscles.size());
    return p->beta[b][m];
  };
  CHECK(beta("Right scapula", "Right deltoid") == 1);
  CHECK(beta("Right humerus", "Right deltoid") == 0);
  CHECK(beta("Right clavicle", "Right pectoralis major") == 0);
  CHECK(beta("Right humerus", "Right latissimus dorsi") == 1);
  CHECK(beta("Thorax", "Right trapezius") == 0);
  CHECK(beta("Left humerus", "Right pectoralis major") == 0);  // a sided bone penalises its own side only
  CHECK(beta("Right femur", "Right gastrocnemius") == 1);
  for (const auto& part : template_catalog())
    if (part.kind == PartKind::Muscle)
      CHECK(std::find(p->muscles.begin(), p->muscles.end(), part.name) != p->muscles.end());
}

TEST_CASE("name presets and the hierarchy read the capsule humanoid's joints", "[anatomy-fit]") {
  const GltfDocument doc = humanoid_document();
  const auto [name, roles] = best_preset(doc.skins[0]);
  CHECK(name == "mixamo");
  CHECK(roles.at("upper_arm_l").size() == 1);
  std::vector<glm::dvec3> pos;
  for (const auto& j : doc.skins[0].joints) pos.push_back(glm::dvec3(j.rest_world[3]));
  for (bool anonymous : {false, true}) {
    HumanoidOptions o;
    o.anonymous = anonymous;
    const GltfDocument d = humanoid_document(o);
    const Humanoid h = analyse_humanoid(d.skins[0], pos, d.primitives[0].positions, {});
    CHECK(h.method == (anonymous ? "hierarchy" : "preset mixamo"));
    CHECK(glm::dot(h.up, glm::dvec3(0, 1, 0)) > 0.99);
    CHECK(glm::dot(h.anterior, glm::dvec3(0, 0, 1)) > 0.95);  // from the toes
    // The character's right is -X: the geometry decides, whatever the names say.
    CHECK(pos[size_t(h.role_joint("upper_arm_r"))].x < 0);
    CHECK(pos[size_t(h.role_joint("thigh_l"))].x > 0);
    CHECK(h.has("clavicle_r"));
    CHECK(h.has("toes_l"));
  }
}

TEST_CASE("the fit puts each template bone inside the right limb of a capsule humanoid", "[anatomy-fit]") {
  const GltfDocument doc = humanoid_document();
  const FitResult r = fit(doc);
  std::map<std::string, glm::dvec3> p;
  for (const auto& j : doc.skins[0].joints) p[j.name] = glm::dvec3(j.rest_world[3]);
  struct Expect {
    const char* bone;
    const char* from;
    const char* to;
    double radius;
  };
  const Expect expect[] = {{"right_humerus", "RightArm", "RightForeArm", 0.09},
                           {"left_humerus", "LeftArm", "LeftForeArm", 0.09},
                           {"right_forearm", "RightForeArm", "RightHand", 0.075},
                           {"left_femur", "LeftUpLeg", "LeftLeg", 0.12},
                           {"right_femur", "RightUpLeg", "RightLeg", 0.12},
                           {"right_shank", "RightLeg", "RightFoot", 0.10},
                           {"left_shank", "LeftLeg", "LeftFoot", 0.10}};
  for (const auto& e : expect) {
    INFO(e.bone);
    const FitMesh* m = bone(r, e.bone);
    REQUIRE(m);
    size_t inside = 0;
    for (const auto& v : m->mesh.positions) inside += to_segment(glm::dvec3(v), p[e.from], p[e.to]) < e.radius;
    CHECK(inside >= 0.95 * double(m->mesh.positions.size()));
    // A long bone stops at its child joint: no triangle (by its centroid) beyond the plane through it.
    const glm::dvec3 d = p[e.to] - p[e.from];
    size_t beyond = 0;
    for (const auto& t : m->mesh.triangles) {
      const glm::dvec3 c = (glm::dvec3(m->mesh.positions[t.x]) + glm::dvec3(m->mesh.positions[t.y]) +
                            glm::dvec3(m->mesh.positions[t.z])) /
                           3.0;
      beyond += glm::dot(c - p[e.from], d) > glm::dot(d, d) * (1 + 1e-9);
    }
    CHECK(beyond == 0);
  }
  const FitMesh* head = bone(r, "head");
  REQUIRE(head);
  CHECK(centroid(head->mesh).y > p["Head"].y);
  // Inside the skin with a one-voxel gap: every bone voxel, at least 99.5% of the muscle voxels.
  const auto& totals = r.report["inside_totals"];
  CHECK(totals["bone_share_with_gap"].get<double>() == 1.0);
  CHECK(totals["muscle_share_with_gap"].get<double>() >= 0.995);
  CHECK(r.manifest["muscles"].size() >= 20);
  // Every template joint is listed, matched or not.
  CHECK(r.report["template_joints"].size() == load_template(default_template_dir()).joints.size());
}

TEST_CASE("a humanoid without hands, or with extra joints, still fits and says what it skipped", "[anatomy-fit]") {
  HumanoidOptions o;
  o.hands = false;
  o.extra_joints = true;
  const FitResult r = fit(humanoid_document(o));
  CHECK(bone(r, "right_humerus"));
  CHECK(bone(r, "left_forearm"));
  CHECK_FALSE(bone(r, "right_hand"));
  bool hand_reported = false;
  for (const auto& p : r.report["parts"])
    if (p["part"] == "Right hand") hand_reported = p.contains("dropped");
  CHECK(hand_reported);
  const auto& extras = r.report["rig"]["extras_keep_gvb"];
  CHECK(std::find(extras.begin(), extras.end(), "Root") != extras.end());
  CHECK(std::find(extras.begin(), extras.end(), "RightArmTwist") != extras.end());
}

TEST_CASE("a skeleton that matches nothing, and a quadruped, are refused with what was found", "[anatomy-fit]") {
  GltfDocument chain = humanoid_document();
  for (size_t j = 0; j < chain.skins[0].joints.size(); ++j) {
    chain.skins[0].joints[j].name = "bone" + std::to_string(j);
    chain.skins[0].joints[j].parent = int(j) - 1;  // one long chain: no limbs
  }
  const std::string none = what([&] { fit(chain); }, ErrorKind::Bind);
  CHECK(none.find("could not match") != std::string::npos);
  CHECK(none.find("upper_arm") != std::string::npos);
  CHECK(none.find("without --anatomy (GVB)") != std::string::npos);
  HumanoidOptions q;
  q.quadruped = true;
  const std::string four = what([&] { fit(humanoid_document(q)); }, ErrorKind::Bind);
  CHECK(four.find("not a standing humanoid") != std::string::npos);
}

TEST_CASE("a --map file sets roles by hand and names unknown joints", "[anatomy-fit]") {
  TempDir dir;
  HumanoidOptions o;
  o.anonymous = true;
  const GltfDocument doc = humanoid_document(o);
  write_file(dir / "map.json", R"({"aiw_joint_map": 1, "joints": {"upper_arm_r": "j6"}})");
  RoleMap roles;
  apply_map_file(doc.skins[0], (dir / "map.json").string(), roles);
  CHECK(roles.at("upper_arm_r") == std::vector<int>{6});
  write_file(dir / "bad.json", R"({"aiw_joint_map": 1, "joints": {"upper_arm_r": "RightArm"}})");
  const std::string e =
      what([&] { apply_map_file(doc.skins[0], (dir / "bad.json").string(), roles); }, ErrorKind::Input);
  CHECK(e.find("'RightArm' is not a joint of the skin") != std::string::npos);
}

TEST_CASE("the fit is deterministic", "[anatomy-fit]") {
  const GltfDocument doc = humanoid_document();
  const FitResult a = fit(doc), b = fit(doc);
  REQUIRE(a.meshes.size() == b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) {
    CHECK(a.meshes[i].path == b.meshes[i].path);
    CHECK(a.meshes[i].mesh.positions == b.meshes[i].mesh.positions);
  }
  CHECK(a.manifest == b.manifest);
}

TEST_CASE("aiw bind --anatomy auto fits and binds a humanoid, and refuses a quadruped", "[anatomy-fit][cli]") {
  TempDir dir;
  const std::string cesium = data_path("rigged/khronos-CesiumMan/CesiumMan.glb").string();
  const CommandResult ok =
      run_aiw("bind " + shell_quote(cesium) + " -o " + shell_quote((dir / "out.glb").string()) +
              " --anatomy auto --resolution 64 --device cpu --report " + shell_quote((dir / "r.json").string()) +
              " --fit-dir " + shell_quote((dir / "fit").string()));
  INFO(ok.output);
  REQUIRE(ok.exit_code == 0);
  const auto rep = nlohmann::json::parse(read_file(dir / "r.json"));
  CHECK(rep["mode"] == "AIW");
  CHECK(rep.contains("anatomy_fit"));
  size_t aiw = 0;
  for (const auto& b : rep["skins"][0]["bones"]) aiw += b["mode"] == "AIW";
  CHECK(aiw >= 15);
  CHECK(fs::exists(dir / "fit" / "anatomy.json"));
  const CommandResult fox = run_aiw("bind " + shell_quote(data_path("rigged/khronos-Fox/Fox.glb").string()) + " -o " +
                                    shell_quote((dir / "fox.glb").string()) + " --anatomy auto --device cpu");
  CHECK(fox.exit_code == 4);
  CHECK(fox.output.find("not a standing humanoid") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "fox.glb"));
}

TEST_CASE("aiw anatomy fit writes a manifest that --anatomy reads, and a humanoid's arm can be raised",
          "[anatomy-fit][cli]") {
  TempDir dir;
  const std::string farmer = data_path("rigged/quaternius-MenFarmer/Farmer.glb").string();
  const CommandResult r = run_aiw("anatomy fit " + shell_quote(farmer) + " -o " + shell_quote((dir / "fit").string()) +
                                  " --resolution 64 -q");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // The fitted anatomy spans the body's four skins; the bind binds them on one grid, as one skin group
  // (pipeline/skin_groups.hpp), and the fit measured on that grid.
  const GltfDocument doc = load_gltf(farmer);
  const std::vector<SkinGroup> groups = group_skins(doc);
  REQUIRE(groups.size() == 1);
  CHECK(groups[0].skins == std::vector<int>{0, 1, 2, 3});  // body, feet, head and trousers
  CHECK(skins_bound_with(doc, 2) == groups[0].skins);
  const Anatomy a = load_anatomy((dir / "fit" / "anatomy.json").string(), doc);
  CHECK(a.bones.size() >= 15);
  INFO((a.warnings.empty() ? std::string() : a.warnings[0]));
  CHECK(a.warnings.empty());
  const CommandResult pose =
      run_aiw("anatomy raise-arm " + shell_quote(farmer) + " -o " + shell_quote((dir / "pose.json").string()));
  REQUIRE(pose.exit_code == 0);
  CHECK(pose.output.find("Shoulder.R") != std::string::npos);
  CHECK(pose.output.find("UpperArm.R") != std::string::npos);
}
