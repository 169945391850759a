// End-to-end tests of `aiw bind` and `aiw compare`: the real executable on the bundled models, with the
// output checked by reloading it and by the Khronos glTF validator.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/gltf_io.hpp"
#include "test_gpu_context.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace aiw;

namespace {

// The aiw executable, its exit code in .exit_code and its stdout+stderr in .output.
aiw::test::CommandResult run(const std::string& args) { return aiw::test::run_aiw(args); }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("aiw-cli-test-" + std::to_string(::getpid())) / name;
  fs::create_directories(d);
  return d;
}

std::string model(const std::string& rel) { return std::string(AIW_DATA_DIR) + "/rigged/" + rel; }

const std::vector<std::string>& kModels = aiw::test::kRiggedModels;

void check_weights(const GltfDocument& doc, int k) {
  for (const auto& p : doc.primitives) {
    REQUIRE(p.original_influences == (k > 4 ? 8 : 4));
    for (size_t v = 0; v < p.positions.size(); ++v) {
      double sum = 0;
      int nonzero = 0;
      for (int i = 0; i < 8; ++i) {
        const float w = p.original_weights[v][i];
        REQUIRE(std::isfinite(w));
        REQUIRE(w >= 0.0f);
        sum += w;
        nonzero += w > 0;
      }
      INFO("mesh " << p.mesh << " vertex " << v);
      REQUIRE(nonzero >= 1);
      REQUIRE(nonzero <= k);
      REQUIRE(std::abs(sum - 1.0) <= 1e-6);
    }
  }
}

int validator_errors(const std::string& file) {
  const std::string cmd = "node " + std::string(AIW_VALIDATOR) + " " + file + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("cli: aiw bind with default settings binds every bundled model", "[cli][slow]") {
  const fs::path dir = scratch("defaults");
  for (const auto& m : kModels) {
    const std::string stem = fs::path(m).stem().string();
    const std::string out = (dir / (stem + ".glb")).string();
    const std::string report = (dir / (stem + ".json")).string();
    const aiw::test::CommandResult r = run("bind " + model(m) + " -o " + out + " --report " + report);
    INFO(m << "\n" << r.output);
    REQUIRE(r.exit_code == 0);
    const GltfDocument in = load_gltf(model(m));
    const GltfDocument doc = load_gltf(out);
    REQUIRE(doc.primitives.size() == in.primitives.size());
    for (size_t i = 0; i < in.primitives.size(); ++i) {
      REQUIRE(doc.primitives[i].positions == in.primitives[i].positions);  // same vertices, same order
      REQUIRE(doc.primitives[i].triangles == in.primitives[i].triangles);
    }
    check_weights(doc, 4);
    CHECK(validator_errors(out) == 0);
    std::ifstream rf(report);
    const nlohmann::json rep = nlohmann::json::parse(rf);
    REQUIRE(rep["stages"].size() >= 5);
    for (const auto& s : rep["stages"]) CHECK(s["seconds"].get<double>() >= 0.0);
    CHECK(rep["peak_memory_bytes"].get<double>() > 0);
    CHECK(rep["skins"][0]["voxels"]["traversable"].get<long>() > 0);
    CHECK(rep["skins"][0]["bones"].size() >= 1);
    if (stem == "RobotExpressive") {  // a joint far from the skinned hands gets no weight, and the report says why
      bool named = false;
      for (const auto& j : rep["skins"][0]["joints"])
        named |= j["name"] == "Hips" && j["role"] == "far outside the skin" &&
                 j["rule"].get<std::string>().find("far-joints") == 0;
      CHECK(named);
    }
  }
}

TEST_CASE("cli: eight influences go to JOINTS_1/WEIGHTS_1, six neighbours work", "[cli]") {
  const fs::path dir = scratch("k8");
  const std::string out = (dir / "fig.glb").string();
  const aiw::test::CommandResult r = run("bind " + model("khronos-RiggedFigure/RiggedFigure.glb") + " -o " + out +
                                         " --resolution 64 --max-influences 8 --prune 0 --neighbors 6 -q");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const GltfDocument doc = load_gltf(out);
  check_weights(doc, 8);
  const auto& attrs = doc.model.meshes[doc.primitives[0].mesh].primitives[doc.primitives[0].primitive].attributes;
  CHECK(attrs.count("JOINTS_1") == 1);
  CHECK(attrs.count("WEIGHTS_1") == 1);
  CHECK(validator_errors(out) == 0);
}

TEST_CASE("cli: a bind against the artist's weights scores close to them", "[cli]") {
  const fs::path dir = scratch("compare");
  const std::string out = (dir / "simple.glb").string();
  REQUIRE(
      run("bind " + model("khronos-RiggedSimple/RiggedSimple.glb") + " -o " + out + " --resolution 64 -q").exit_code ==
      0);
  const std::string json = (dir / "score.json").string();
  const aiw::test::CommandResult r =
      run("compare " + model("khronos-RiggedSimple/RiggedSimple.glb") + " " + out + " --json " + json);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream jf(json);
  const nlohmann::json j = nlohmann::json::parse(jf);
  CHECK(j["deformation_rms"].get<double>() < 0.01);  // random weights score about 0.14
  CHECK(j["dominant_agreement"].get<double>() > 0.8);
  // a file against itself is a perfect match
  const aiw::test::CommandResult self = run("compare " + out + " " + out);
  CHECK(self.output.find("deformation RMS     0.00000") != std::string::npos);
}

TEST_CASE("cli: bad input exits non-zero with a clear message and writes nothing", "[cli]") {
  const fs::path dir = scratch("bad");
  const std::string out = (dir / "out.glb").string();
  // an existing output must survive a failed bind untouched
  { std::ofstream(out) << "keep me"; }

  SECTION("a missing input file is a usage error") {
    const aiw::test::CommandResult r = run("bind " + (dir / "nope.glb").string() + " -o " + out);
    CHECK(r.exit_code == 2);
  }
  SECTION("a truncated .glb is an input error naming the file") {
    const std::string cut = (dir / "cut.glb").string();
    std::ifstream src(model("khronos-CesiumMan/CesiumMan.glb"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(src)), {});
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, 1000);
    const aiw::test::CommandResult r = run("bind " + cut + " -o " + out);
    CHECK(r.exit_code == 3);
    CHECK(r.output.find("cut.glb") != std::string::npos);
  }
  SECTION("an output folder that does not exist is an output error") {
    const aiw::test::CommandResult r =
        run("bind " + model("khronos-SimpleSkin/SimpleSkin.gltf") + " -o " + (dir / "no/such/out.glb").string());
    CHECK(r.exit_code == 5);
    CHECK(!fs::exists(dir / "no"));
  }
  SECTION("an output that is not .glb or .gltf is a usage error") {
    const aiw::test::CommandResult r =
        run("bind " + model("khronos-SimpleSkin/SimpleSkin.gltf") + " -o " + (dir / "out.obj").string());
    CHECK(r.exit_code == 2);
  }
  SECTION("an unknown weight function is a usage error naming the choices") {
    const aiw::test::CommandResult r =
        run("bind " + model("khronos-SimpleSkin/SimpleSkin.gltf") + " -o " + out + " --weights blender");
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("auto,heat,eq2") != std::string::npos);
  }
  SECTION("joints that exclude every bone make the bind fail") {
    const aiw::test::CommandResult r =
        run("bind " + model("khronos-SimpleSkin/SimpleSkin.gltf") + " -o " + out + " --exclude-joints '*'");
    CHECK(r.exit_code == 4);
    CHECK(r.output.find("no joint can carry weight") != std::string::npos);
  }
  std::ifstream kept(out);
  std::string content((std::istreambuf_iterator<char>(kept)), {});
  CHECK(content == "keep me");
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("cli: --verify proves the Vulkan path equal to the CPU reference on every bundled model", "[cli][gpu]") {
  if (!aiw::test::gpu_test_context()) return;  // no Vulkan device and AIW_ALLOW_NO_VULKAN=1
  const fs::path dir = scratch("verify");
  for (const auto& m : kModels) {
    const std::string stem = fs::path(m).stem().string();
    const std::string gpu = (dir / (stem + ".gpu.glb")).string(), cpu = (dir / (stem + ".cpu.glb")).string();
    const std::string report = (dir / (stem + ".json")).string();
    aiw::test::CommandResult r =
        run("bind " + model(m) + " -o " + gpu + " --resolution 96 --device gpu --verify -q --report " + report);
    INFO(m << "\n" << r.output);
    REQUIRE(r.exit_code == 0);
    std::ifstream rf(report);
    const nlohmann::json rep = nlohmann::json::parse(rf);
    CHECK(rep["device"]["path"] == "gpu");
    CHECK(rep["skins"][0]["distance"]["verified"].is_string());
    r = run("bind " + model(m) + " -o " + cpu + " --resolution 96 --device cpu -q");
    REQUIRE(r.exit_code == 0);
    // the same weights, bit for bit: the two files are identical
    std::ifstream a(gpu, std::ios::binary), b(cpu, std::ios::binary);
    const std::string ga((std::istreambuf_iterator<char>(a)), {}), cb((std::istreambuf_iterator<char>(b)), {});
    CHECK(ga == cb);
  }
}

TEST_CASE("cli: every game character of the dev set binds on both paths, the same bytes, validator-clean",
          "[cli][gpu]") {
  // The twelve Quaternius models (IK rigs, outfits in several skins, thin legs, NaN stored weights) at a test
  // resolution; the defaults (256) are measured by tools/devset.js and in the README.
  const fs::path dir = scratch("game");
  const bool gpu = aiw::test::gpu_test_context() != nullptr;
  for (const std::string m :
       {"Wolf/Wolf", "Deer/Deer", "Alpaca/Alpaca", "Trex/Trex", "Velociraptor/Velociraptor", "Spider/Spider",
        "Wasp/Wasp", "MenFarmer/Farmer", "MenSwat/Swat", "WomenWitch/Witch", "WomenMedieval/Medieval", "Leela/Leela"}) {
    const std::string in = model("quaternius-" + m + ".glb"), stem = fs::path(m).filename().string();
    const std::string cpu = (dir / (stem + ".cpu.glb")).string(), gpu_out = (dir / (stem + ".gpu.glb")).string();
    aiw::test::CommandResult r = run("bind " + in + " -o " + cpu + " --resolution 64 --device cpu -q");
    INFO(m << "\n" << r.output);
    REQUIRE(r.exit_code == 0);
    const GltfDocument doc = load_gltf(cpu);
    check_weights(doc, 4);
    CHECK(validator_errors(cpu) == 0);
    if (!gpu) continue;
    r = run("bind " + in + " -o " + gpu_out + " --resolution 64 --device gpu --verify -q");
    REQUIRE(r.exit_code == 0);
    std::ifstream a(gpu_out, std::ios::binary), b(cpu, std::ios::binary);
    const std::string ga((std::istreambuf_iterator<char>(a)), {}), cb((std::istreambuf_iterator<char>(b)), {});
    CHECK(ga == cb);
  }
}

TEST_CASE("cli: --verify needs the Vulkan path", "[cli]") {
  const aiw::test::CommandResult r = run("bind " + model("khronos-SimpleSkin/SimpleSkin.gltf") + " -o " +
                                         (scratch("verify-cpu") / "x.glb").string() + " --device cpu --verify");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--verify") != std::string::npos);
}

TEST_CASE("cli: a grid too large for the device fails at once, naming what it needs and what fits", "[cli][gpu]") {
  if (!aiw::test::gpu_test_context()) return;
  const fs::path out = scratch("too-large") / "big.glb";
  const aiw::test::CommandResult r = run("bind " + model("khronos-CesiumMan/CesiumMan.glb") + " -o " + out.string() +
                                         " --resolution 2048 --device gpu -q");
  INFO(r.output);
  CHECK(r.exit_code == 6);
  CHECK(r.output.find("MiB") != std::string::npos);
  CHECK(r.output.find("largest resolution that fits is") != std::string::npos);
  CHECK(!fs::exists(out));
}

TEST_CASE("cli: without a Vulkan loader aiw binds on the CPU, and says why the device commands cannot run", "[cli]") {
  // aiw opens the loader at run time (src/vk/vk_api.hpp); AIW_VULKAN_LIBRARY names one that is not there.
  const std::string env = "AIW_VULKAN_LIBRARY=/nonexistent/libvulkan.so.1 ";
  const fs::path out = scratch("no-loader") / "out.glb";
  const auto aiw = [&](const std::string& args) { return aiw::test::run_command(env + AIW_EXE + " " + args); };
  const auto r = aiw("bind " + model("khronos-RiggedSimple/RiggedSimple.glb") + " -o " + out.string());
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("using the CPU reference") != std::string::npos);
  CHECK(r.output.find("apt-get install libvulkan1") != std::string::npos);
  CHECK(fs::exists(out));
  const fs::path out2 = scratch("no-loader") / "gpu.glb";
  const auto g =
      aiw("bind " + model("khronos-RiggedSimple/RiggedSimple.glb") + " -o " + out2.string() + " --device gpu");
  INFO(g.output);
  CHECK(g.exit_code == 6);
  CHECK(g.output.find("/nonexistent/libvulkan.so.1 cannot be opened") != std::string::npos);
  CHECK_FALSE(fs::exists(out2));
  const fs::path png = scratch("no-loader") / "preview.png";
  const auto p = aiw("preview " + out.string() + " -o " + png.string());
  INFO(p.output);
  CHECK(p.exit_code == 6);
  CHECK(p.output.find("libvulkan1") != std::string::npos);
  CHECK_FALSE(fs::exists(png));
}
