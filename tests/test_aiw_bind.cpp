// End-to-end AIW binds through the real executable: bone meshes as sources, a muscle whose pass
// penalty pushes a bone's influence back, and the errors of an anatomy that does not fit the skin.
// The skin is RiggedSimple, a cylinder of radius ~1 along z from -4.6 to 4.6 with joints Bone and Bone.001.

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/gltf_io.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace aiw;

namespace {

const std::string kSkin = std::string(AIW_DATA_DIR) + "/rigged/khronos-RiggedSimple/RiggedSimple.glb";

void write_box(const fs::path& path, glm::dvec3 lo, glm::dvec3 hi) {
  std::ofstream f(path);
  for (int i = 0; i < 8; ++i)
    f << "v " << ((i & 1) ? hi.x : lo.x) << " " << ((i & 2) ? hi.y : lo.y) << " " << ((i & 4) ? hi.z : lo.z) << "\n";
  // outward-facing quads of the cube (1-based indices, corner bit order x=1, y=2, z=4)
  f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

// The aiw executable, its exit code in .exit_code and its stdout+stderr in .output.
aiw::test::CommandResult run(const std::string& args) { return aiw::test::run_aiw(args); }

fs::path make_anatomy(const std::string& name, double beta, glm::dvec3 upper_lo, glm::dvec3 upper_hi) {
  const fs::path dir = fs::temp_directory_path() / ("aiw-aiw-test-" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  write_box(dir / "lower.obj", {-0.3, -0.3, -4.0}, {0.3, 0.3, -0.8});
  write_box(dir / "upper.obj", upper_lo, upper_hi);
  write_box(dir / "middle.obj", {-1.0, -1.0, -0.3}, {1.0, 1.0, 0.3});  // the whole cross-section
  nlohmann::json m = {{"aiw_anatomy", 1},
                      {"units", "m"},
                      {"bones",
                       {{{"name", "Lower"}, {"joint", "Bone"}, {"meshes", {"lower.obj"}}},
                        {{"name", "Upper"}, {"joint", "Bone.001"}, {"meshes", {"upper.obj"}}}}},
                      {"muscles", {{{"name", "Middle"}, {"meshes", {"middle.obj"}}}}},
                      {"beta", {{"values", {{"Upper", {{"Middle", beta}}}}}}}};
  std::ofstream(dir / "anatomy.json") << m.dump(2);
  return dir;
}

// Sum of joint `joint`'s weight over the vertices with z < 0.3 (below the muscle band's top).
double lower_half_weight(const std::string& file, int joint) {
  const GltfDocument doc = load_gltf(file);
  double sum = 0;
  for (const auto& p : doc.primitives)
    for (size_t v = 0; v < p.positions.size(); ++v)
      if (p.positions[v].z < 0.3)
        for (int i = 0; i < 8; ++i)
          if (p.original_joints[v][i] == joint) sum += p.original_weights[v][i];
  return sum;
}

}  // namespace

TEST_CASE("aiw bind: bone meshes are the sources and a muscle's beta pushes a bone back", "[aiw]") {
  const fs::path plain = make_anatomy("beta0", 0.0, {-0.3, -0.3, 0.8}, {0.3, 0.3, 4.0});
  const fs::path hard = make_anatomy("beta3", 3.0, {-0.3, -0.3, 0.8}, {0.3, 0.3, 4.0});
  const std::string out0 = (plain / "out.glb").string(), out3 = (hard / "out.glb").string();
  const std::string rep = (hard / "report.json").string();
  aiw::test::CommandResult r =
      run("bind " + kSkin + " -o " + out0 + " --resolution 64 -q --anatomy " + (plain / "anatomy.json").string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  r = run("bind " + kSkin + " -o " + out3 + " --resolution 64 -q --anatomy " + (hard / "anatomy.json").string() +
          " --report " + rep);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream rf(rep);
  const nlohmann::json report = nlohmann::json::parse(rf);
  CHECK(report["mode"] == "AIW");
  const auto& bones = report["skins"][0]["bones"];
  REQUIRE(bones.size() == 2);
  for (const auto& b : bones) {
    CHECK(b["mode"] == "AIW");
    CHECK(b["sources"].get<long>() > 100);  // a box of voxels, not a segment
  }
  CHECK(report["skins"][0]["muscles"][0]["voxels"].get<long>() > 0);
  // With beta = 3 the upper bone's paths into the lower half cost 4x through the muscle band.
  const double w0 = lower_half_weight(out0, 1), w3 = lower_half_weight(out3, 1);
  INFO("upper bone's weight on the lower half: beta 0 -> " << w0 << ", beta 3 -> " << w3);
  CHECK(w3 < 0.8 * w0);
}

TEST_CASE("aiw bind: a bone mesh outside the skin is an error naming the bone", "[aiw]") {
  const fs::path dir = make_anatomy("outside", 1.0, {-0.3, -0.3, 8.0}, {0.3, 0.3, 9.0});
  const std::string out = (dir / "out.glb").string();
  const aiw::test::CommandResult r =
      run("bind " + kSkin + " -o " + out + " --resolution 64 -q --anatomy " + (dir / "anatomy.json").string());
  CHECK(r.exit_code == 3);
  CHECK(r.output.find("'Upper'") != std::string::npos);
  CHECK(r.output.find("outside the skin") != std::string::npos);
  CHECK(!fs::exists(out));
}

TEST_CASE("aiw bind: a bone mesh inside the skin's box but in no voxel of it is refused", "[aiw]") {
  // a thin box outside the cylinder's surface but inside its bounding box corner
  const fs::path dir = make_anatomy("corner", 1.0, {0.85, 0.85, 1.0}, {1.0, 1.0, 2.0});
  const aiw::test::CommandResult r = run("bind " + kSkin + " -o " + (dir / "out.glb").string() +
                                         " --resolution 64 -q --anatomy " + (dir / "anatomy.json").string());
  CHECK(r.exit_code == 3);
  CHECK(r.output.find("'Upper'") != std::string::npos);
}
