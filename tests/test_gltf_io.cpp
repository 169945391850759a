// Tests of load_gltf / save_gltf: every bundled rigged model loads and survives a round trip that
// writes its own weights back (and passes the Khronos validator); hand-made tiny glTFs cover the
// decoding corners (strips, fans, quantized, strided and sparse accessors) and the error messages.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <regex>

#include "core/error.hpp"
#include "io/gltf_io.hpp"
#include "test_util.hpp"

using namespace aiw;
using aiw::test::TempDir;
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Helpers

std::vector<fs::path> bundled_models() { return test::rigged_model_files(); }

fs::path bundled(const std::string& folder, const std::string& file) {
  return test::data_path("rigged/" + folder + "/" + file);
}

// The file's own influences as a k-influence set (k = 4 or 8; the extra slots are zero).
std::vector<PrimitiveInfluences> own_influences(const GltfDocument& doc, int k) {
  std::vector<PrimitiveInfluences> out;
  for (const SkinnedPrimitive& p : doc.primitives) {
    PrimitiveInfluences in;
    in.k = k;
    in.joints = p.original_joints;
    in.weights = p.original_weights;
    for (size_t v = 0; v < in.joints.size(); ++v) {
      for (int s = 4; s < kMaxInfluences; ++s) in.joints[v][s] = 0, in.weights[v][s] = 0;
      if (!p.original_valid[v]) in.weights[v][0] = 1;  // an unusable stored row (Wasp's NaN): joint 0 instead
    }
    out.push_back(std::move(in));
  }
  return out;
}

std::vector<unsigned char> image_bytes(const tinygltf::Model& model, size_t i) {
  const tinygltf::Image& image = model.images[i];
  if (image.bufferView < 0) return image.image;
  const tinygltf::BufferView& view = model.bufferViews[image.bufferView];
  const auto& data = model.buffers[view.buffer].data;
  return {data.begin() + std::ptrdiff_t(view.byteOffset),
          data.begin() + std::ptrdiff_t(view.byteOffset + view.byteLength)};
}

struct ValidatorReport {
  bool ran = false;
  int errors = -1, infos = -1;
  std::string output;
};

ValidatorReport validate(const fs::path& file) {
  ValidatorReport report;
  if (!test::have_program("node")) return report;
  auto result = test::run_command("node " + test::shell_quote(AIW_VALIDATOR) + " " + test::shell_quote(file.string()));
  report.output = result.output;
  std::smatch m;
  if (std::regex_search(result.output, m, std::regex("errors=(\\d+) warnings=\\d+ infos=(\\d+)"))) {
    report.ran = true;
    report.errors = std::stoi(m[1]);
    report.infos = std::stoi(m[2]);
  }
  return report;
}

void require_valid(const fs::path& output, const fs::path& input) {
  ValidatorReport out = validate(output);
  if (!out.ran) {
    WARN("glTF-Validator not run (node or tools/node_modules missing): " << out.output);
    return;
  }
  INFO(out.output);
  CHECK(out.errors == 0);
  // Dropped accessors and views would show up as UNUSED_OBJECT infos.
  ValidatorReport in = validate(input);
  if (in.ran) CHECK(out.infos <= in.infos);
}

bool has_attribute(const tinygltf::Primitive& p, const std::string& name) { return p.attributes.count(name) > 0; }

void require_same_scene(const tinygltf::Model& a, const tinygltf::Model& b) {
  REQUIRE(a.nodes.size() == b.nodes.size());
  for (size_t n = 0; n < a.nodes.size(); ++n) {
    CHECK(a.nodes[n].name == b.nodes[n].name);
    CHECK(a.nodes[n].translation == b.nodes[n].translation);
    CHECK(a.nodes[n].rotation == b.nodes[n].rotation);
    CHECK(a.nodes[n].scale == b.nodes[n].scale);
    CHECK(a.nodes[n].matrix == b.nodes[n].matrix);
    CHECK(a.nodes[n].children == b.nodes[n].children);
    CHECK(a.nodes[n].mesh == b.nodes[n].mesh);
    CHECK(a.nodes[n].skin == b.nodes[n].skin);
  }
  REQUIRE(a.animations.size() == b.animations.size());
  for (size_t i = 0; i < a.animations.size(); ++i) {
    const auto &x = a.animations[i], &y = b.animations[i];
    CHECK(x.name == y.name);
    REQUIRE(x.channels.size() == y.channels.size());
    for (size_t c = 0; c < x.channels.size(); ++c) {
      CHECK(x.channels[c].target_node == y.channels[c].target_node);
      CHECK(x.channels[c].target_path == y.channels[c].target_path);
      CHECK(x.channels[c].sampler == y.channels[c].sampler);
    }
    REQUIRE(x.samplers.size() == y.samplers.size());
    for (size_t s = 0; s < x.samplers.size(); ++s) {
      CHECK(a.accessors[x.samplers[s].input].count == b.accessors[y.samplers[s].input].count);
      CHECK(a.accessors[x.samplers[s].output].count == b.accessors[y.samplers[s].output].count);
      CHECK(x.samplers[s].interpolation == y.samplers[s].interpolation);
    }
  }
  CHECK(a.materials.size() == b.materials.size());
  CHECK(a.textures.size() == b.textures.size());
  REQUIRE(a.images.size() == b.images.size());
  for (size_t i = 0; i < a.images.size(); ++i) CHECK(image_bytes(a, i) == image_bytes(b, i));
  REQUIRE(a.meshes.size() == b.meshes.size());
  for (size_t m = 0; m < a.meshes.size(); ++m) {
    CHECK(a.meshes[m].weights == b.meshes[m].weights);
    REQUIRE(a.meshes[m].primitives.size() == b.meshes[m].primitives.size());
    for (size_t p = 0; p < a.meshes[m].primitives.size(); ++p) {
      const auto &x = a.meshes[m].primitives[p], &y = b.meshes[m].primitives[p];
      CHECK(x.material == y.material);
      REQUIRE(x.targets.size() == y.targets.size());
      for (size_t t = 0; t < x.targets.size(); ++t) CHECK(x.targets[t].size() == y.targets[t].size());
      const auto &pa = a.accessors[x.attributes.at("POSITION")], &pb = b.accessors[y.attributes.at("POSITION")];
      CHECK(pa.minValues == pb.minValues);
      CHECK(pa.maxValues == pb.maxValues);
    }
  }
  REQUIRE(a.skins.size() == b.skins.size());
  for (size_t s = 0; s < a.skins.size(); ++s) CHECK(a.skins[s].joints == b.skins[s].joints);
  CHECK(a.extensionsUsed == b.extensionsUsed);
  CHECK(a.extensionsRequired == b.extensionsRequired);
}

void require_same_primitives(const GltfDocument& a, const GltfDocument& b,
                             const std::vector<PrimitiveInfluences>& written) {
  REQUIRE(a.primitives.size() == b.primitives.size());
  for (size_t i = 0; i < a.primitives.size(); ++i) {
    const SkinnedPrimitive &x = a.primitives[i], &y = b.primitives[i];
    CHECK(x.mesh == y.mesh);
    CHECK(x.primitive == y.primitive);
    CHECK(x.skin == y.skin);
    REQUIRE(x.positions.size() == y.positions.size());
    CHECK(x.positions == y.positions);
    CHECK(x.triangles == y.triangles);
    REQUIRE(y.original_influences == written[i].k);
    size_t mismatches = 0;
    for (size_t v = 0; v < y.positions.size(); ++v)
      for (int s = 0; s < written[i].k; ++s) {
        if (y.original_joints[v][s] != written[i].joints[v][s] && written[i].weights[v][s] != 0) ++mismatches;
        if (std::abs(y.original_weights[v][s] - written[i].weights[v][s]) > 1e-6f) ++mismatches;
      }
    CHECK(mismatches == 0);
  }
  REQUIRE(a.skins.size() == b.skins.size());
  for (size_t s = 0; s < a.skins.size(); ++s) {
    REQUIRE(a.skins[s].joints.size() == b.skins[s].joints.size());
    for (size_t j = 0; j < a.skins[s].joints.size(); ++j) {
      CHECK(a.skins[s].joints[j].name == b.skins[s].joints[j].name);
      CHECK(a.skins[s].joints[j].parent == b.skins[s].joints[j].parent);
      CHECK(a.skins[s].joints[j].inverse_bind == b.skins[s].joints[j].inverse_bind);
    }
  }
}

template <class F>
Error require_error(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  FAIL("expected an aiw::Error");
  return Error(ErrorKind::Internal, "unreachable");
}

void require_input_error(const fs::path& file, const std::string& fragment) {
  Error e = require_error([&] { load_gltf(file.string()); });
  INFO(e.what());
  CHECK(e.kind() == ErrorKind::Input);
  CHECK(std::string(e.what()).find(file.filename().string()) != std::string::npos);
  CHECK(std::string(e.what()).find(fragment) != std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Tiny hand-made glTFs: one triangle-ish mesh skinned to one joint, buffer as a data URI.

std::string base64(const std::string& in) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t n = uint32_t(uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) n |= uint32_t(uint8_t(in[i + 1])) << 8;
    if (i + 2 < in.size()) n |= uint8_t(in[i + 2]);
    out += table[n >> 18 & 63];
    out += table[n >> 12 & 63];
    out += i + 1 < in.size() ? table[n >> 6 & 63] : '=';
    out += i + 2 < in.size() ? table[n & 63] : '=';
  }
  return out;
}

template <class T>
void append_raw(std::string& bytes, const std::vector<T>& values) {
  bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  while (bytes.size() % 4) bytes.push_back('\0');
}

struct TinyGltf {
  nlohmann::json json;
  std::string bin;
  void write(const fs::path& path) {
    json["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    test::write_file(path, json.dump(1));
  }
};

// Positions (xyz triples) and optional 16-bit indices, drawn with `mode`, on a node with skin 0 (one
// joint, node 1 "root") unless `skinned` is false.
TinyGltf tiny_gltf(const std::vector<float>& xyz, const std::vector<uint16_t>& indices, int mode, bool skinned = true) {
  TinyGltf g;
  append_raw(g.bin, xyz);
  size_t index_offset = g.bin.size();
  append_raw(g.bin, indices);
  std::vector<float> lo(3, INFINITY), hi(3, -INFINITY);
  for (size_t i = 0; i < xyz.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], xyz[i]), hi[i % 3] = std::max(hi[i % 3], xyz[i]);
  auto& j = g.json;
  j["asset"] = {{"version", "2.0"}};
  j["scene"] = 0;
  j["scenes"] = {{{"nodes", {0, 1}}}};
  j["nodes"] = {{{"mesh", 0}, {"name", "body"}}, {{"name", "root"}}};
  if (skinned) {
    j["nodes"][0]["skin"] = 0;
    j["skins"] = {{{"joints", {1}}}};
  }
  nlohmann::json primitive = {{"attributes", {{"POSITION", 0}}}, {"mode", mode}};
  j["bufferViews"] = {{{"buffer", 0}, {"byteLength", xyz.size() * 4}, {"target", 34962}}};
  j["accessors"] = {{{"bufferView", 0},
                     {"componentType", 5126},
                     {"count", xyz.size() / 3},
                     {"type", "VEC3"},
                     {"min", lo},
                     {"max", hi}}};
  if (!indices.empty()) {
    primitive["indices"] = 1;
    j["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", indices.size() * 2}, {"target", 34963}});
    j["accessors"].push_back(
        {{"bufferView", 1}, {"componentType", 5123}, {"count", indices.size()}, {"type", "SCALAR"}});
  }
  j["meshes"] = {{{"name", "tiny"}, {"primitives", {primitive}}}};
  return g;
}

const std::vector<float> kQuad = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};

// Gives tiny_gltf's primitive (made with indices: two buffer views before these) JOINTS_0 (bytes) and
// WEIGHTS_0 (floats), four vertices.
void add_influences(TinyGltf& g, const std::vector<uint8_t>& joints, const std::vector<float>& weights) {
  const size_t joints_at = g.bin.size();
  append_raw(g.bin, joints);
  const size_t weights_at = g.bin.size();
  append_raw(g.bin, weights);
  g.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", joints_at}, {"byteLength", 16}});
  g.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", weights_at}, {"byteLength", 64}});
  g.json["accessors"].push_back({{"bufferView", 2}, {"componentType", 5121}, {"count", 4}, {"type", "VEC4"}});
  g.json["accessors"].push_back({{"bufferView", 3}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}});
  g.json["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = 2;
  g.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = 3;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Bundled models

TEST_CASE("gltf: every bundled model loads with the skins and skinned primitives it is known to have", "[gltf]") {
  struct Expected {
    std::string folder, file;
    std::vector<size_t> joints_per_skin;
    std::vector<size_t> vertices_per_primitive;
  };
  const std::vector<Expected> expected = {
      {"khronos-CesiumMan", "CesiumMan.glb", {19}, {3273}},
      {"khronos-Fox", "Fox.glb", {24}, {1728}},
      {"khronos-RiggedFigure", "RiggedFigure.glb", {19}, {370}},
      {"khronos-RiggedSimple", "RiggedSimple.glb", {2}, {160}},
      {"khronos-SimpleSkin", "SimpleSkin.gltf", {2}, {10}},
      {"threejs-RobotExpressive", "RobotExpressive.glb", {43, 43}, {256, 298, 256, 298}},
      {"quaternius-Alpaca", "Alpaca.glb", {46}, {94, 2404, 1344, 76, 180, 52, 6}},
      {"quaternius-Deer", "Deer.glb", {46}, {828, 2654, 156, 366, 160, 100, 12}},
      {"quaternius-Leela", "Leela.glb", {17}, {3163}},
      {"quaternius-MenFarmer",
       "Farmer.glb",
       {49, 49, 49, 49},
       {1060, 4862, 576, 256, 1862, 464, 304, 606, 512, 328, 128, 48}},
      {"quaternius-MenSwat", "Swat.glb", {49, 49, 49, 49}, {2780, 2086, 1384, 1102, 1834, 1218, 268, 1448, 2131}},
      {"quaternius-Spider", "Spider.glb", {39}, {3925, 1536}},
      {"quaternius-Trex", "Trex.glb", {29}, {652, 272, 1976, 280, 316}},
      {"quaternius-Velociraptor", "Velociraptor.glb", {29}, {264, 2032, 280}},
      {"quaternius-Wasp", "Wasp.glb", {29}, {5423, 480, 1073, 496}},
      {"quaternius-Wolf", "Wolf.glb", {51}, {2642, 1282, 32, 38}},
      {"quaternius-WomenMedieval",
       "Medieval.glb",
       {51, 51, 51, 51},
       {822, 536, 776, 3740, 136, 456, 64, 1104, 610, 128, 2176, 1218, 786, 360}},
      {"quaternius-WomenWitch",
       "Witch.glb",
       {51, 51, 51, 51},
       {1306, 3892, 394, 70, 368, 674, 192, 4684, 48, 306, 134, 688, 1188}},
  };
  for (const Expected& e : expected) {
    SECTION(e.file) {
      GltfDocument doc = load_gltf(bundled(e.folder, e.file).string());
      REQUIRE(doc.skins.size() == e.joints_per_skin.size());
      for (size_t s = 0; s < doc.skins.size(); ++s) {
        CHECK(doc.skins[s].joints.size() == e.joints_per_skin[s]);
        int roots = 0;
        for (size_t j = 0; j < doc.skins[s].joints.size(); ++j) {
          int parent = doc.skins[s].joints[j].parent;
          CHECK(parent < int(doc.skins[s].joints.size()));
          CHECK(parent != int(j));
          roots += parent == -1;
        }
        CHECK(roots >= 1);
      }
      REQUIRE(doc.primitives.size() == e.vertices_per_primitive.size());
      for (size_t i = 0; i < doc.primitives.size(); ++i) {
        const SkinnedPrimitive& p = doc.primitives[i];
        CHECK(p.positions.size() == e.vertices_per_primitive[i]);
        CHECK(!p.triangles.empty());
        CHECK(p.original_influences == 4);
        for (const auto& t : p.triangles) REQUIRE(std::max({t.x, t.y, t.z}) < p.positions.size());
        for (size_t v = 0; v < p.positions.size(); ++v) {
          float sum = 0;
          for (float w : p.original_weights[v]) sum += w;
          REQUIRE(sum == Approx(p.original_valid[v] ? 1.0f : 0.0f).margin(1e-5));
        }
        if (e.file != "Wasp.glb") CHECK(p.invalid_original_rows() == 0);
      }
      CHECK(doc.node_parent.size() == doc.model.nodes.size());
    }
  }
}

TEST_CASE("gltf: Wasp's NaN weights are unusable rows, counted in one warning, and the model still loads", "[gltf]") {
  GltfDocument doc = load_gltf(bundled("quaternius-Wasp", "Wasp.glb").string());
  size_t invalid = 0;
  for (const auto& p : doc.primitives) invalid += p.invalid_original_rows();
  CHECK(invalid > 0);
  int warned = 0;
  for (const std::string& w : doc.warnings) warned += w.find("with a NaN or infinite weight") != std::string::npos;
  CHECK(warned == 1);
}

TEST_CASE("gltf: a skin whose skeleton is not a common root of its joints is mended, with a warning", "[gltf]") {
  GltfDocument doc = load_gltf(bundled("quaternius-Wolf", "Wolf.glb").string());
  const int root = doc.model.skins[0].skeleton;
  REQUIRE(root >= 0);
  CHECK(doc.model.nodes[size_t(root)].name == "AnimalArmature");  // the armature holds the IK controllers too
  CHECK(doc.skins[0].skeleton == root);
  for (int j : doc.model.skins[0].joints) {
    bool below = false;
    for (int a = j; a != -1 && !below; a = doc.node_parent[size_t(a)]) below = a == root;
    CHECK(below);
  }
  int warned = 0;
  for (const std::string& w : doc.warnings) warned += w.find("is not a common root of its joints") != std::string::npos;
  CHECK(warned == 1);
}

TEST_CASE("gltf: a joint's tip nodes are its child nodes that are neither joints nor meshes", "[gltf]") {
  GltfDocument doc = load_gltf(bundled("quaternius-Wolf", "Wolf.glb").string());
  const Skin& s = doc.skins[0];
  for (const SkinJoint& j : s.joints) {
    if (j.name == "Tail8") {
      REQUIRE(j.tips.size() == 1);
      CHECK(j.tips[0].name == "Tail8_end");
      CHECK(glm::length(glm::dvec3(j.tips[0].local[3])) > 0);
    }
    if (j.name == "Tail7") CHECK(j.tips.empty());  // its child is a joint
  }
  // RobotExpressive's rigid meshes under joints are not tips
  GltfDocument robot = load_gltf(bundled("threejs-RobotExpressive", "RobotExpressive.glb").string());
  for (const SkinJoint& j : robot.skins[0].joints)
    for (const TipNode& t : j.tips) CHECK(robot.model.nodes[size_t(t.node)].mesh < 0);
}

TEST_CASE("gltf: RobotExpressive's weights that do not sum to 1 are normalised with one warning", "[gltf]") {
  GltfDocument doc = load_gltf(bundled("threejs-RobotExpressive", "RobotExpressive.glb").string());
  int weight_warnings = 0;
  for (const std::string& w : doc.warnings) weight_warnings += w.find("normalised") != std::string::npos;
  CHECK(weight_warnings == 1);
}

TEST_CASE("gltf: every bundled model survives a round trip with its own weights", "[gltf]") {
  for (const fs::path& file : bundled_models()) {
    SECTION(file.filename().string()) {
      TempDir dir("aiw-gltf");
      GltfDocument doc = load_gltf(file.string());
      auto written = own_influences(doc, 4);
      fs::path out = dir / ("out" + file.extension().string());
      save_gltf(doc, written, out.string());
      GltfDocument back = load_gltf(out.string());
      require_same_primitives(doc, back, written);
      require_same_scene(doc.model, back.model);
      for (const auto& p : back.primitives)
        CHECK(!has_attribute(back.model.meshes[p.mesh].primitives[p.primitive], "JOINTS_1"));
      require_valid(out, file);
      // Only the output (and, for .gltf, its .bin) is left: no temporary files.
      auto entries = dir.entries();
      CHECK(entries.size() == (file.extension() == ".gltf" ? 2u : 1u));
    }
  }
}

TEST_CASE("gltf: CesiumMan's embedded texture is written back byte for byte in a buffer view", "[gltf]") {
  TempDir dir("aiw-gltf");
  GltfDocument doc = load_gltf(bundled("khronos-CesiumMan", "CesiumMan.glb").string());
  REQUIRE(doc.model.images.size() == 1);
  REQUIRE(doc.model.images[0].bufferView >= 0);
  auto original = image_bytes(doc.model, 0);
  REQUIRE(original.size() > 1000);
  save_gltf(doc, own_influences(doc, 4), (dir / "out.glb").string());
  GltfDocument back = load_gltf((dir / "out.glb").string());
  CHECK(back.model.images[0].bufferView >= 0);
  CHECK(back.model.images[0].mimeType == doc.model.images[0].mimeType);
  CHECK(image_bytes(back.model, 0) == original);
}

TEST_CASE("gltf: a round trip with 8 influences writes JOINTS_1/WEIGHTS_1, and 4 removes them again", "[gltf]") {
  TempDir dir("aiw-gltf");
  fs::path input = bundled("khronos-CesiumMan", "CesiumMan.glb");
  GltfDocument doc = load_gltf(input.string());
  auto written = own_influences(doc, 8);
  // Move 10% of each vertex's weight to slot 4, on the lowest joint it does not already use.
  for (auto& in : written)
    for (size_t v = 0; v < in.joints.size(); ++v) {
      uint16_t spare = 0;
      auto used = [&](uint16_t j) {
        for (int s = 0; s < 4; ++s)
          if (in.weights[v][s] > 0 && in.joints[v][s] == j) return true;
        return false;
      };
      while (used(spare)) ++spare;
      for (int s = 0; s < 4; ++s) in.weights[v][s] *= 0.9f;
      in.joints[v][4] = spare;
      in.weights[v][4] = 0.1f;
    }
  save_gltf(doc, written, (dir / "eight.glb").string());
  GltfDocument eight = load_gltf((dir / "eight.glb").string());
  require_same_primitives(doc, eight, written);
  require_same_scene(doc.model, eight.model);
  require_valid(dir / "eight.glb", input);

  auto four = own_influences(doc, 4);
  save_gltf(eight, four, (dir / "four.glb").string());
  GltfDocument back = load_gltf((dir / "four.glb").string());
  require_same_primitives(doc, back, four);
  const auto& primitive = back.model.meshes[back.primitives[0].mesh].primitives[back.primitives[0].primitive];
  CHECK(!has_attribute(primitive, "JOINTS_1"));
  CHECK(!has_attribute(primitive, "WEIGHTS_1"));
  // The dropped _1 accessors and views are gone: the same counts as a direct 4-influence save.
  save_gltf(doc, four, (dir / "direct.glb").string());
  GltfDocument direct = load_gltf((dir / "direct.glb").string());
  CHECK(back.model.accessors.size() == direct.model.accessors.size());
  CHECK(back.model.bufferViews.size() == direct.model.bufferViews.size());
  CHECK(back.model.accessors.size() == doc.model.accessors.size());
  require_valid(dir / "four.glb", input);
}

TEST_CASE("gltf: SimpleSkin's four external buffers are written into one .bin next to the output", "[gltf]") {
  TempDir dir("aiw-gltf");
  GltfDocument doc = load_gltf(bundled("khronos-SimpleSkin", "SimpleSkin.gltf").string());
  fs::create_directories(dir / "sub folder");
  fs::path out = dir.path() / "sub folder" / "my skin.gltf";
  save_gltf(doc, own_influences(doc, 4), out.string());
  CHECK(fs::exists(dir.path() / "sub folder" / "my skin.bin"));
  GltfDocument back = load_gltf(out.string());
  CHECK(back.model.buffers.size() == 1);
  CHECK(back.model.buffers[0].uri == "my%20skin.bin");
  require_same_primitives(doc, back, own_influences(doc, 4));
  require_valid(out, bundled("khronos-SimpleSkin", "SimpleSkin.gltf"));
}

TEST_CASE("gltf: a .glb written as .gltf and back keeps its texture and passes the validator", "[gltf]") {
  TempDir dir("aiw-gltf");
  fs::path input = bundled("khronos-CesiumMan", "CesiumMan.glb");
  GltfDocument doc = load_gltf(input.string());
  auto written = own_influences(doc, 4);
  save_gltf(doc, written, (dir / "man.gltf").string());
  CHECK(fs::exists(dir / "man.bin"));
  GltfDocument as_gltf = load_gltf((dir / "man.gltf").string());
  require_same_primitives(doc, as_gltf, written);
  require_same_scene(doc.model, as_gltf.model);
  require_valid(dir / "man.gltf", input);
  save_gltf(as_gltf, written, (dir / "man.glb").string());
  GltfDocument back = load_gltf((dir / "man.glb").string());
  require_same_scene(doc.model, back.model);
  require_valid(dir / "man.glb", input);
}

// ---------------------------------------------------------------------------------------------
// Decoding corners

TEST_CASE("gltf: triangle strips and fans are turned into triangles, points and lines into none", "[gltf]") {
  TempDir dir("aiw-gltf");
  SECTION("strip") {
    tiny_gltf(kQuad, {0, 1, 2, 3}, 5).write(dir / "strip.gltf");
    GltfDocument doc = load_gltf((dir / "strip.gltf").string());
    REQUIRE(doc.primitives.size() == 1);
    CHECK(doc.primitives[0].triangles == std::vector<glm::uvec3>{{0, 1, 2}, {1, 3, 2}});
    CHECK(doc.primitives[0].original_influences == 0);
    CHECK(doc.skins[0].joints[0].inverse_bind == glm::dmat4(1.0));  // the skin has none
    CHECK(doc.skins[0].joints[0].name == "root");
  }
  SECTION("fan without indices") {
    tiny_gltf(kQuad, {}, 6).write(dir / "fan.gltf");
    GltfDocument doc = load_gltf((dir / "fan.gltf").string());
    CHECK(doc.primitives[0].triangles == std::vector<glm::uvec3>{{1, 2, 0}, {2, 3, 0}});
  }
  SECTION("triangles") {
    tiny_gltf(kQuad, {0, 1, 2, 2, 1, 3}, 4).write(dir / "list.gltf");
    GltfDocument doc = load_gltf((dir / "list.gltf").string());
    CHECK(doc.primitives[0].triangles == std::vector<glm::uvec3>{{0, 1, 2}, {2, 1, 3}});
    CHECK(doc.primitives[0].positions[3] == glm::vec3(1, 1, 0));
  }
  SECTION("lines") {
    tiny_gltf(kQuad, {0, 1, 2, 3}, 1).write(dir / "lines.gltf");
    GltfDocument doc = load_gltf((dir / "lines.gltf").string());
    CHECK(doc.primitives[0].triangles.empty());
    CHECK(doc.primitives[0].positions.size() == 4);
    bool warned = false;
    for (const auto& w : doc.warnings) warned = warned || w.find("points or lines") != std::string::npos;
    CHECK(warned);
  }
}

TEST_CASE("gltf: a tiny file without weights gets them on save and passes the validator", "[gltf]") {
  TempDir dir("aiw-gltf");
  tiny_gltf(kQuad, {0, 1, 2, 2, 1, 3}, 4).write(dir / "tiny.gltf");
  GltfDocument doc = load_gltf((dir / "tiny.gltf").string());
  PrimitiveInfluences in;
  in.joints.assign(4, {});
  in.weights.assign(4, {});
  for (auto& row : in.weights) row[0] = 1;
  save_gltf(doc, {in}, (dir / "tiny-out.glb").string());
  GltfDocument back = load_gltf((dir / "tiny-out.glb").string());
  CHECK(back.primitives[0].original_influences == 4);
  CHECK(back.primitives[0].positions == doc.primitives[0].positions);
  require_valid(dir / "tiny-out.glb", dir / "tiny.gltf");
}

TEST_CASE("gltf: positions are decoded from strided, normalized-integer and sparse accessors", "[gltf]") {
  TempDir dir("aiw-gltf");
  TinyGltf g;
  // Three SHORT positions, 8 bytes apart (2 bytes of padding each), then one sparse replacement.
  append_raw(g.bin, std::vector<int16_t>{32767, 0, 0, 0, 0, 32767, 0, 0, 0, 0, -32767, 0});
  append_raw(g.bin, std::vector<uint8_t>{2});                 // at 24: sparse index
  append_raw(g.bin, std::vector<int16_t>{16384, -16384, 0});  // at 28: sparse value
  auto& j = g.json;
  j["asset"] = {{"version", "2.0"}};
  j["extensionsUsed"] = {"KHR_mesh_quantization"};
  j["extensionsRequired"] = {"KHR_mesh_quantization"};
  j["nodes"] = {{{"mesh", 0}, {"skin", 0}}, {{"name", "root"}}};
  j["skins"] = {{{"joints", {1}}}};
  j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}};
  j["bufferViews"] = {{{"buffer", 0}, {"byteLength", 24}, {"byteStride", 8}},
                      {{"buffer", 0}, {"byteOffset", 24}, {"byteLength", 1}},
                      {{"buffer", 0}, {"byteOffset", 28}, {"byteLength", 6}}};
  j["accessors"] = {
      {{"bufferView", 0},
       {"componentType", 5122},
       {"normalized", true},
       {"count", 3},
       {"type", "VEC3"},
       {"sparse",
        {{"count", 1}, {"indices", {{"bufferView", 1}, {"componentType", 5121}}}, {"values", {{"bufferView", 2}}}}}}};
  g.write(dir / "quantized.gltf");
  GltfDocument doc = load_gltf((dir / "quantized.gltf").string());
  const auto& p = doc.primitives[0].positions;
  REQUIRE(p.size() == 3);
  CHECK(p[0] == glm::vec3(1, 0, 0));
  CHECK(p[1] == glm::vec3(0, 1, 0));
  CHECK(p[2].x == Approx(16384 / 32767.0));
  CHECK(p[2].y == Approx(-16384 / 32767.0));
  CHECK(p[2].z == 0);
  CHECK(doc.primitives[0].triangles == std::vector<glm::uvec3>{{0, 1, 2}});

  // Buffer views at unaligned offsets survive the repacking on save.
  PrimitiveInfluences in;
  in.joints.assign(3, {});
  in.weights.assign(3, {});
  for (auto& row : in.weights) row[0] = 1;
  save_gltf(doc, {in}, (dir / "quantized-out.glb").string());
  CHECK(load_gltf((dir / "quantized-out.glb").string()).primitives[0].positions == p);
}

TEST_CASE("gltf: node matrices follow translation * rotation * scale and the parent chain", "[gltf]") {
  tinygltf::Node node;
  node.translation = {1, 2, 3};
  node.rotation = {0, 0, std::sqrt(0.5), std::sqrt(0.5)};  // 90 degrees about +z, [x,y,z,w]
  node.scale = {2, 2, 2};
  glm::dvec4 p = node_local_matrix(node) * glm::dvec4(1, 0, 0, 1);
  CHECK(p.x == Approx(1));
  CHECK(p.y == Approx(4));
  CHECK(p.z == Approx(3));

  tinygltf::Node with_matrix;
  with_matrix.matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1};  // column-major: translation last
  CHECK(node_local_matrix(with_matrix)[3] == glm::dvec4(5, 6, 7, 1));

  GltfDocument doc;
  doc.node_parent = {-1, 0, 1};
  std::vector<glm::dmat4> local(3, node_local_matrix(with_matrix));
  auto world = node_world_matrices(doc, local);
  CHECK(world[2][3] == glm::dvec4(15, 18, 21, 1));
}

TEST_CASE("gltf: RiggedSimple's second joint is the child of its first", "[gltf]") {
  GltfDocument doc = load_gltf(bundled("khronos-RiggedSimple", "RiggedSimple.glb").string());
  REQUIRE(doc.skins[0].joints.size() == 2);
  CHECK(doc.skins[0].joints[0].parent == -1);
  CHECK(doc.skins[0].joints[1].parent == 0);
  CHECK(doc.skins[0].joints[1].node == doc.model.skins[0].joints[1]);
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST_CASE("gltf: a truncated .glb is an input error naming the file", "[gltf]") {
  TempDir dir("aiw-gltf");
  std::string bytes = test::read_file(bundled("khronos-CesiumMan", "CesiumMan.glb"));
  test::write_file(dir / "CesiumMan-cut.glb", bytes.substr(0, 1000));
  require_input_error(dir / "CesiumMan-cut.glb", "truncated");
}

TEST_CASE("gltf: a missing file is an input error saying it cannot be opened", "[gltf]") {
  TempDir dir("aiw-gltf");
  require_input_error(dir / "no-such-model.glb", "cannot open");
}

TEST_CASE("gltf: a NaN position is an input error naming mesh, primitive and vertex", "[gltf]") {
  TempDir dir("aiw-gltf");
  std::vector<float> xyz = kQuad;
  xyz[4] = NAN;
  auto g = tiny_gltf(xyz, {0, 1, 2}, 4);
  g.json["accessors"][0].erase("min");  // the NaN made these meaningless anyway
  g.json["accessors"][0].erase("max");
  g.write(dir / "nan.gltf");
  require_input_error(dir / "nan.gltf", "mesh 0 'tiny' primitive 0: vertex 1 has a non-finite position");
}

TEST_CASE("gltf: a file with a mesh but no skin is an input error saying to rig it first", "[gltf]") {
  TempDir dir("aiw-gltf");
  tiny_gltf(kQuad, {0, 1, 2}, 4, false).write(dir / "static.gltf");
  require_input_error(dir / "static.gltf", "has no skinned mesh");
}

TEST_CASE("gltf: a skin that no mesh node uses is an input error too", "[gltf]") {
  TempDir dir("aiw-gltf");
  auto g = tiny_gltf(kQuad, {0, 1, 2}, 4);
  g.json["nodes"][0].erase("skin");
  g.write(dir / "unused-skin.gltf");
  require_input_error(dir / "unused-skin.gltf", "no node with both mesh and skin");
}

TEST_CASE("gltf: an index out of range is an input error naming the index", "[gltf]") {
  TempDir dir("aiw-gltf");
  tiny_gltf(kQuad, {0, 1, 7}, 4).write(dir / "bad-index.gltf");
  require_input_error(dir / "bad-index.gltf", "index 2 (value 7) is out of range");
}

TEST_CASE("gltf: an accessor running past its buffer view is an input error", "[gltf]") {
  TempDir dir("aiw-gltf");
  auto g = tiny_gltf(kQuad, {0, 1, 2}, 4);
  g.json["accessors"][0]["count"] = 5;
  g.write(dir / "long-accessor.gltf");
  require_input_error(dir / "long-accessor.gltf", "accessor 0 (POSITION) runs past the end of buffer view 0");
}

TEST_CASE("gltf: a mesh skinned by two different skins is an input error naming both", "[gltf]") {
  TempDir dir("aiw-gltf");
  auto g = tiny_gltf(kQuad, {0, 1, 2}, 4);
  g.json["nodes"].push_back({{"mesh", 0}, {"skin", 1}});
  g.json["skins"].push_back({{"joints", {1}}});
  g.json["scenes"][0]["nodes"].push_back(2);
  g.write(dir / "two-skins.gltf");
  require_input_error(dir / "two-skins.gltf", "with skin 0 and by node 2 with skin 1");
}

TEST_CASE("gltf: a node hierarchy with a cycle is an input error", "[gltf]") {
  TempDir dir("aiw-gltf");
  auto g = tiny_gltf(kQuad, {0, 1, 2}, 4);
  g.json["nodes"].push_back({{"name", "a"}, {"children", {3}}});
  g.json["nodes"].push_back({{"name", "b"}, {"children", {2}}});
  g.write(dir / "cycle.gltf");
  require_input_error(dir / "cycle.gltf", "cycle");
}

TEST_CASE("gltf: a weighted joint index beyond the skin makes the row unusable, with one warning", "[gltf]") {
  TempDir dir("aiw-gltf");
  auto g = tiny_gltf(kQuad, {0, 1, 2}, 4);
  add_influences(g, {0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
  g.write(dir / "bad-joint.gltf");
  const GltfDocument doc = load_gltf((dir / "bad-joint.gltf").string());
  REQUIRE(doc.primitives[0].original_valid == std::vector<uint8_t>{1, 0, 1, 1});
  CHECK(doc.primitives[0].original_weights[1][0] == 0.0f);
  int warned = 0;
  for (const auto& w : doc.warnings) warned += w.find("1 weighting a joint outside their skin") != std::string::npos;
  CHECK(warned == 1);
}

TEST_CASE("gltf: NaN, negative and all-zero stored weights are counted in one warning and marked unusable", "[gltf]") {
  TempDir dir("aiw-gltf");
  auto g = tiny_gltf(kQuad, {0, 1, 2}, 4);
  add_influences(g, std::vector<uint8_t>(16, 0), {NAN, 0, 0, 0, -0.5f, 1.5f, 0, 0, 0, 0, 0, 0, 0.25f, 0.25f, 0, 0});
  g.write(dir / "broken.gltf");
  const GltfDocument doc = load_gltf((dir / "broken.gltf").string());
  const SkinnedPrimitive& p = doc.primitives[0];
  CHECK(p.original_valid == std::vector<uint8_t>{0, 0, 0, 1});
  CHECK(p.invalid_original_rows() == 3);
  CHECK(p.original_weights[0][0] == 0.0f);  // unusable rows read as unweighted, never NaN
  CHECK(p.original_weights[3][0] == 0.5f);  // the last row is normalised
  int warned = 0;
  for (const auto& w : doc.warnings)
    warned += w.find(
                  "1 with a NaN or infinite weight, 1 with a negative weight, 1 with all weights zero, 1 summing to "
                  "0.5..0.5") != std::string::npos;
  CHECK(warned == 1);
}

TEST_CASE("gltf: a save into a missing folder is an output error and leaves no file", "[gltf]") {
  TempDir dir("aiw-gltf");
  GltfDocument doc = load_gltf(bundled("khronos-RiggedSimple", "RiggedSimple.glb").string());
  std::string out = (dir / "missing" / "out.glb").string();
  Error e = require_error([&] { save_gltf(doc, own_influences(doc, 4), out); });
  CHECK(e.kind() == ErrorKind::Output);
  CHECK(std::string(e.what()).find(out) != std::string::npos);
  CHECK(dir.entries().empty());
}

TEST_CASE("gltf: a save over an existing file replaces it atomically", "[gltf]") {
  TempDir dir("aiw-gltf");
  GltfDocument doc = load_gltf(bundled("khronos-RiggedSimple", "RiggedSimple.glb").string());
  fs::path out = dir / "out.glb";
  test::write_file(out, "not a glTF");
  save_gltf(doc, own_influences(doc, 4), out.string());
  CHECK(load_gltf(out.string()).primitives.size() == 1);
  CHECK(dir.entries() == std::vector<std::string>{"out.glb"});
}

TEST_CASE("gltf: a failed save leaves an existing output untouched and no temporary file", "[gltf]") {
  TempDir dir("aiw-gltf");
  GltfDocument doc = load_gltf(bundled("khronos-RiggedSimple", "RiggedSimple.glb").string());
  fs::path out = dir / "out.glb";
  test::write_file(out, "precious");
  // A folder where the temporary file would go makes the write fail.
  fs::create_directory(out.string() + ".tmp-" + std::to_string(::getpid()));
  Error e = require_error([&] { save_gltf(doc, own_influences(doc, 4), out.string()); });
  CHECK(e.kind() == ErrorKind::Output);
  CHECK(test::read_file(out) == "precious");
  fs::remove(out.string() + ".tmp-" + std::to_string(::getpid()));
  CHECK(dir.entries() == std::vector<std::string>{"out.glb"});
}
