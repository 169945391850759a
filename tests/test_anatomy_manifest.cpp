// Tests of the OBJ reader (io/obj_io), the β presets (io/beta_presets) and the anatomy manifest
// (io/anatomy_manifest). Every fixture is written into a fresh temporary folder by the test itself.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "io/anatomy_manifest.hpp"
#include "io/beta_presets.hpp"
#include "io/obj_io.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A temporary folder, removed with everything in it when the test ends.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "aiw-anatomy-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
};

// An axis-aligned cube as OBJ text: 8 vertices, 6 quads, outward winding. `base` is the number of
// vertices already in the file before this cube (face indices are offset by it).
std::string cube_obj(double cx, double cy, double cz, double h, int base = 0) {
  std::ostringstream s;
  s << "# cube\no cube\n";
  for (int i = 0; i < 8; ++i)
    s << "v " << cx + ((i & 1) ? h : -h) << " " << cy + ((i & 2) ? h : -h) << " " << cz + ((i & 4) ? h : -h) << "\n";
  const int faces[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (const auto& q : faces)
    s << "f " << q[0] + base << " " << q[1] + base << " " << q[2] + base << " " << q[3] + base << "\n";
  return s.str();
}

// Runs `f`, which must throw aiw::Error of kind Input; returns its message.
std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const aiw::Error& e) {
    CHECK(e.kind() == aiw::ErrorKind::Input);
    return e.what();
  }
  FAIL("no aiw::Error was thrown");
  return "";
}

aiw::GltfDocument make_doc() {
  aiw::GltfDocument doc;
  doc.path = "test.glb";
  aiw::Skin skin;
  skin.index = 0;
  skin.name = "body";
  for (const char* name : {"spine", "clavicle_r", "shoulder_r", "upperarm_r", "lowerarm_r", "upperarm_l"}) {
    aiw::SkinJoint j;
    j.name = name;
    skin.joints.push_back(j);
  }
  doc.skins.push_back(skin);
  return doc;
}

// A folder with four bone cubes and four muscle cubes (mm), and a manifest that uses them.
struct Fixture {
  TempDir dir;
  json manifest;
  aiw::GltfDocument doc = make_doc();

  Fixture() {
    dir.write("bones/thorax.obj", cube_obj(0, 0, 1300, 50));
    dir.write("bones/clavicle.obj", cube_obj(-100, -100, 1340, 10));
    dir.write("bones/scapula.obj", cube_obj(-120, 0, 1300, 20));
    dir.write("bones/humerus.obj", cube_obj(-200, -70, 1200, 15));
    dir.write("muscles/lateral_deltoid.obj", cube_obj(-210, -60, 1300, 10));
    dir.write("muscles/trapezius.obj", cube_obj(-60, 0, 1400, 20));
    dir.write("muscles/biceps_long.obj", cube_obj(-190, -90, 1200, 10));
    dir.write("muscles/infraspinatus.obj", cube_obj(-130, 10, 1290, 10));
    manifest = {
        {"aiw_anatomy", 1},
        {"units", "mm"},
        {"bones", json::array({
                      {{"name", "Thorax"}, {"joint", "spine"}, {"meshes", {"bones/thorax.obj"}}},
                      {{"name", "Clavicle"}, {"joint", "clavicle_r"}, {"meshes", {"bones/clavicle.obj"}}},
                      {{"name", "Scapula"}, {"joint", "shoulder_r"}, {"meshes", {"bones/scapula.obj"}}},
                      {{"name", "Humerus"}, {"joint", "upperarm_r"}, {"meshes", {"bones/humerus.obj"}}},
                  })},
        {"muscles", json::array({
                        {{"name", "Lateral deltoid"}, {"meshes", {"muscles/lateral_deltoid.obj"}}},
                        {{"name", "Trapezius"}, {"meshes", {"muscles/trapezius.obj"}}},
                        {{"name", "biceps_brachii_long_head"}, {"meshes", {"muscles/biceps_long.obj"}}},
                        {{"name", "Infraspinatus"}, {"meshes", {"muscles/infraspinatus.obj"}}},
                    })},
        {"beta", {{"preset", "seed-table-1"}}},
    };
  }

  std::string write_manifest(const std::string& text) const { return dir.write("anatomy.json", text); }
  aiw::Anatomy load() const { return aiw::load_anatomy(write_manifest(manifest.dump(2)), doc); }
  std::string load_error() const {
    return input_error([&] { load(); });
  }
};

int bone_index(const aiw::Anatomy& a, const std::string& name) {
  for (size_t i = 0; i < a.bones.size(); ++i)
    if (a.bones[i].name == name) return static_cast<int>(i);
  FAIL("no bone " << name);
  return -1;
}

int muscle_index(const aiw::Anatomy& a, const std::string& name) {
  for (size_t i = 0; i < a.muscles.size(); ++i)
    if (a.muscles[i].name == name) return static_cast<int>(i);
  FAIL("no muscle " << name);
  return -1;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

// ---------------------------------------------------------------------------------------------
// OBJ

TEST_CASE("obj: quads and pentagons are fan-triangulated", "[anatomy]") {
  TempDir dir;
  const auto path = dir.write("poly.obj",
                              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 3 1 0\nv 2.5 2 0\nv 2 1 0\n"
                              "f 1 2 3 4\nf 5 6 7 8 9\n");
  const aiw::TriMesh m = aiw::load_obj(path);
  REQUIRE(m.positions.size() == 9);
  REQUIRE(m.triangles.size() == 2 + 3);
  CHECK(m.triangles[0] == glm::uvec3(0, 1, 2));
  CHECK(m.triangles[1] == glm::uvec3(0, 2, 3));
  CHECK(m.triangles[2] == glm::uvec3(4, 5, 6));
  CHECK(m.triangles[4] == glm::uvec3(4, 7, 8));
  CHECK(m.positions[7] == glm::vec3(2.5f, 2.0f, 0.0f));
}

TEST_CASE("obj: negative indices count back from the last vertex defined so far", "[anatomy]") {
  TempDir dir;
  const auto path = dir.write("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf -4 -3 -1\nf 1 -2 4\n");
  const aiw::TriMesh m = aiw::load_obj(path);
  REQUIRE(m.triangles.size() == 3);
  CHECK(m.triangles[0] == glm::uvec3(0, 1, 2));
  CHECK(m.triangles[1] == glm::uvec3(0, 1, 3));
  CHECK(m.triangles[2] == glm::uvec3(0, 2, 3));
}

TEST_CASE("obj: v/t, v//n and v/t/n faces use the vertex index, and comments, CRLF and other statements are skipped",
          "[anatomy]") {
  TempDir dir;
  const auto path = dir.write("forms.obj",
                              "# a comment\r\n"
                              "mtllib x.mtl\r\no thing\r\ng group\r\ns 1\r\nusemtl skin\r\n"
                              "v 0 0 0 1.0\r\nv 1 0 0   # trailing comment\r\n\tv  0 1 0\r\nv +1 1 -0.5e1\r\n"
                              "vt 0 0\r\nvt 1 0\r\nvn 0 0 1\r\n"
                              "\r\n"
                              "f 1/1 2/2 3/1\r\nf 1//1 3//1 4//1\r\nf 2/1/1 4/2/1 3/1/1\r\n"
                              "l 1 2\r\n");
  const aiw::TriMesh m = aiw::load_obj(path);
  REQUIRE(m.positions.size() == 4);
  REQUIRE(m.triangles.size() == 3);
  CHECK(m.positions[3] == glm::vec3(1.0f, 1.0f, -5.0f));
  CHECK(m.triangles[0] == glm::uvec3(0, 1, 2));
  CHECK(m.triangles[1] == glm::uvec3(0, 2, 3));
  CHECK(m.triangles[2] == glm::uvec3(1, 3, 2));
}

TEST_CASE("obj: errors name the file and the line", "[anatomy]") {
  TempDir dir;
  SECTION("a number that does not parse") {
    const auto path = dir.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1x 0\nf 1 2 3\n");
    const auto msg = input_error([&] { aiw::load_obj(path); });
    CHECK(contains(msg, path + ":3:"));
    CHECK(contains(msg, "'1x'"));
  }
  SECTION("a vertex with two coordinates") {
    const auto path = dir.write("short.obj", "v 0 0\n");
    CHECK(contains(input_error([&] { aiw::load_obj(path); }), path + ":1:"));
  }
  SECTION("an index past the last vertex") {
    const auto path = dir.write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\nf 1 2 9\n");
    const auto msg = input_error([&] { aiw::load_obj(path); });
    CHECK(contains(msg, path + ":6:"));
    CHECK(contains(msg, "9"));
  }
  SECTION("a relative index before the first vertex") {
    const auto path = dir.write("rel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
    CHECK(contains(input_error([&] { aiw::load_obj(path); }), path + ":4:"));
  }
  SECTION("index 0") {
    const auto path = dir.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    CHECK(contains(input_error([&] { aiw::load_obj(path); }), path + ":4:"));
  }
  SECTION("a face with two vertices") {
    const auto path = dir.write("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
    CHECK(contains(input_error([&] { aiw::load_obj(path); }), path + ":3:"));
  }
  SECTION("a garbled face vertex") {
    const auto path = dir.write("garbled.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3a\n");
    CHECK(contains(input_error([&] { aiw::load_obj(path); }), path + ":4:"));
  }
  SECTION("no faces") {
    const auto path = dir.write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    CHECK(contains(input_error([&] { aiw::load_obj(path); }), "no faces"));
  }
  SECTION("a missing file") {
    const auto path = (dir.path / "nothing.obj").string();
    CHECK(contains(input_error([&] { aiw::load_obj(path); }), path));
  }
}

TEST_CASE("obj: a 60k-triangle file loads quickly", "[anatomy]") {
  TempDir dir;
  std::ostringstream s;
  const int n = 174;  // (n-1)^2 * 2 = 59858 triangles
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) s << "v " << x * 1.25 << " " << y * -0.5 << " " << 1000.125 + x * y * 1e-3 << "\n";
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x + 1;
      s << "f " << a << "//1 " << a + 1 << "//1 " << a + n + 1 << "//1 " << a + n << "//1\n";
    }
  const auto path = dir.write("grid.obj", s.str());
  const auto t0 = std::chrono::steady_clock::now();
  const aiw::TriMesh m = aiw::load_obj(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(m.triangles.size() == size_t(2 * (n - 1) * (n - 1)));
  CHECK(m.positions.back().x == Approx(1.25 * (n - 1)));
  CHECK(seconds < 2.0);  // about 0.03 s in a release build; generous for sanitizer builds
}

// ---------------------------------------------------------------------------------------------
// Presets

TEST_CASE("beta presets: seed-table-1 is Table 1 with columns Clavicle, Scapula, Humerus and Thorax 0", "[anatomy]") {
  REQUIRE(aiw::beta_preset_names() == std::vector<std::string>{"seed-table-1", "full-body"});
  const aiw::BetaPreset* p = aiw::find_beta_preset("Seed-Table-1");
  REQUIRE(p != nullptr);
  CHECK(aiw::find_beta_preset("table-1") == nullptr);
  REQUIRE(p->bones == std::vector<std::string>{"Thorax", "Clavicle", "Scapula", "Humerus"});
  REQUIRE(p->muscles.size() == 10);
  for (size_t m = 0; m < p->muscles.size(); ++m) {
    const bool torso = m >= 7;  // Pectoralis major, Trapezius, Latissimus dorsi: 0 1 1
    CHECK(p->beta[0][m] == 0.0);
    CHECK(p->beta[1][m] == (torso ? 0.0 : 1.0));
    CHECK(p->beta[2][m] == 1.0);
    CHECK(p->beta[3][m] == (torso ? 1.0 : 0.0));
  }
  CHECK(p->muscles[7] == "Pectoralis major");
  CHECK(aiw::anatomy_name_key("Biceps brachii (long head)") == aiw::anatomy_name_key("biceps_brachii_long_head"));
  CHECK(aiw::anatomy_name_key("Latissimus-Dorsi") == "latissimusdorsi");
}

// ---------------------------------------------------------------------------------------------
// Manifest

TEST_CASE("anatomy manifest: a valid manifest loads with mm->m scaling and the transform applied", "[anatomy]") {
  Fixture f;
  // Z up (BodyParts3D) to Y up (glTF): -90 degrees about X, then lift by 0.5 m.
  const double s = std::sqrt(0.5);
  f.manifest["transform"] = {{"rotation", {-s, 0, 0, s}}, {"translation", {0, 0.5, 0}}};
  f.dir.write("bones/scapula.obj", "v 10 20 30\nv 11 20 30\nv 10 21 30\nf 1 2 3\n");
  const aiw::Anatomy a = f.load();
  REQUIRE(a.bones.size() == 4);
  REQUIRE(a.muscles.size() == 4);
  const auto& scapula = a.bones[bone_index(a, "Scapula")];
  CHECK(scapula.joint == "shoulder_r");
  CHECK(scapula.skin == 0);
  CHECK(scapula.joint_index == 2);
  CHECK(scapula.source == "bones/scapula.obj");
  REQUIRE(scapula.mesh.positions.size() == 3);
  // (10, 20, 30) mm -> (0.010, 0.020, 0.030) m -> rotated (x, z, -y) -> + (0, 0.5, 0)
  const glm::vec3 p = scapula.mesh.positions[0];
  CHECK(p.x == Approx(0.010).margin(1e-6));
  CHECK(p.y == Approx(0.530).margin(1e-6));
  CHECK(p.z == Approx(-0.020).margin(1e-6));
  CHECK(a.path == (f.dir.path / "anatomy.json").string());
  CHECK(a.beta.size() == 4);
  CHECK(a.beta[0].size() == 4);
}

TEST_CASE("anatomy manifest: units, skin_units and a column-major matrix combine as documented", "[anatomy]") {
  Fixture f;
  f.manifest["units"] = 0.001;  // metres per unit: millimetres
  f.manifest["skin_units"] = "cm";
  f.manifest["transform"] = {{"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1}}};
  f.dir.write("bones/scapula.obj", "v 10 20 30\nv 11 20 30\nv 10 21 30\nf 1 2 3\n");
  const aiw::Anatomy a = f.load();
  const glm::vec3 p = a.bones[bone_index(a, "Scapula")].mesh.positions[0];
  // (10, 20, 30) mm = (1, 2, 3) cm, times 2, plus (1, 2, 3)
  CHECK(p.x == Approx(3.0));
  CHECK(p.y == Approx(6.0));
  CHECK(p.z == Approx(9.0));
}

TEST_CASE("anatomy manifest: a mirroring transform reverses the triangle winding", "[anatomy]") {
  Fixture f;
  f.manifest["transform"] = {{"scale", {-1, 1, 1}}};
  f.dir.write("bones/scapula.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const aiw::Anatomy a = f.load();
  const auto& m = a.bones[bone_index(a, "Scapula")].mesh;
  CHECK(m.triangles[0] == glm::uvec3(0, 2, 1));
  CHECK(m.positions[1].x == Approx(-0.001));
}

TEST_CASE("anatomy manifest: the seed-table-1 preset gives Table 1 as docs/method.md reads it", "[anatomy]") {
  Fixture f;
  const aiw::Anatomy a = f.load();
  const int thorax = bone_index(a, "Thorax"), clavicle = bone_index(a, "Clavicle");
  const int scapula = bone_index(a, "Scapula"), humerus = bone_index(a, "Humerus");
  const int deltoid = muscle_index(a, "Lateral deltoid"), trapezius = muscle_index(a, "Trapezius");
  const int biceps = muscle_index(a, "biceps_brachii_long_head"), infra = muscle_index(a, "Infraspinatus");
  CHECK(a.beta[scapula][deltoid] == 1.0);
  CHECK(a.beta[clavicle][deltoid] == 1.0);
  CHECK(a.beta[humerus][deltoid] == 0.0);
  CHECK(a.beta[clavicle][trapezius] == 0.0);
  CHECK(a.beta[scapula][trapezius] == 1.0);
  CHECK(a.beta[humerus][trapezius] == 1.0);
  CHECK(a.beta[scapula][biceps] == 1.0);  // matched to "Biceps brachii (long head)"
  CHECK(a.beta[humerus][biceps] == 0.0);
  for (size_t m = 0; m < a.muscles.size(); ++m) CHECK(a.beta[thorax][m] == 0.0);
  for (size_t b = 0; b < a.bones.size(); ++b) CHECK(a.beta[b][infra] == 0.0);  // not in the table

  // One warning lists the preset muscles the manifest lacks; another the manifest muscle the preset lacks.
  int preset_warnings = 0;
  for (const auto& w : a.warnings) {
    if (contains(w, "not in the manifest")) {
      ++preset_warnings;
      CHECK(contains(w, "Anterior deltoid"));
      CHECK(contains(w, "Latissimus dorsi"));
      CHECK_FALSE(contains(w, "Trapezius"));
    }
  }
  CHECK(preset_warnings == 1);
  bool uncovered = false;
  for (const auto& w : a.warnings) uncovered = uncovered || contains(w, "Infraspinatus");
  CHECK(uncovered);
}

TEST_CASE("anatomy manifest: beta.values override the preset and add new entries", "[anatomy]") {
  Fixture f;
  f.manifest["beta"]["values"] = {{"Scapula", {{"Trapezius", 2.5}, {"infraspinatus", 0.75}}},
                                  {"thorax", {{"Lateral-Deltoid", 3}}}};
  const aiw::Anatomy a = f.load();
  CHECK(a.beta[bone_index(a, "Scapula")][muscle_index(a, "Trapezius")] == 2.5);
  CHECK(a.beta[bone_index(a, "Scapula")][muscle_index(a, "Infraspinatus")] == 0.75);
  CHECK(a.beta[bone_index(a, "Thorax")][muscle_index(a, "Lateral deltoid")] == 3.0);
  CHECK(a.beta[bone_index(a, "Humerus")][muscle_index(a, "Trapezius")] == 1.0);  // preset, untouched
}

TEST_CASE("anatomy manifest: without a preset every beta not given is 0", "[anatomy]") {
  Fixture f;
  f.manifest["beta"] = {{"values", {{"Humerus", {{"Trapezius", 1}}}}}};
  const aiw::Anatomy a = f.load();
  for (size_t b = 0; b < a.bones.size(); ++b)
    for (size_t m = 0; m < a.muscles.size(); ++m)
      CHECK(a.beta[b][m] ==
            ((int(b) == bone_index(a, "Humerus") && int(m) == muscle_index(a, "Trapezius")) ? 1.0 : 0.0));
}

TEST_CASE("anatomy manifest: the keep clip keeps only the x<0 half of a mesh spanning both sides", "[anatomy]") {
  Fixture f;
  // Left cube, one stray vertex, right cube (its faces after the 9 vertices before it).
  f.dir.write("muscles/both_sides.obj", cube_obj(-100, 0, 1300, 10) + "v 0 0 0\n" + cube_obj(100, 0, 1300, 10, 9));
  f.manifest["muscles"][1] = {
      {"name", "Trapezius"}, {"meshes", {"muscles/both_sides.obj"}}, {"keep", {{"axis", "x"}, {"max", 0.0}}}};
  const aiw::Anatomy a = f.load();
  const auto& m = a.muscles[muscle_index(a, "Trapezius")];
  CHECK(m.mesh.triangles.size() == 12);
  CHECK(m.mesh.positions.size() == 8);  // unreferenced vertices are dropped
  for (const auto& p : m.mesh.positions) CHECK(p.x < 0.0f);
  CHECK(contains(m.source, "keep x <= 0"));

  SECTION("a clip that keeps nothing is an error naming the entry") {
    f.manifest["muscles"][1]["keep"] = json::array({{{"axis", "x"}, {"min", 500}}});
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Trapezius'"));
    CHECK(contains(msg, "keep"));
  }
}

TEST_CASE("anatomy manifest: a bone can be a mesh node of the input glTF, with its world transform", "[anatomy]") {
  Fixture f;
  tinygltf::Model& model = f.doc.model;
  // Buffer: 4 positions interleaved with one padding float (stride 16), then 6 uint16 indices.
  const float verts[4][4] = {{0, 0, 0, 9}, {1, 0, 0, 9}, {1, 1, 0, 9}, {0, 1, 0, 9}};
  const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  tinygltf::Buffer buffer;
  buffer.data.resize(sizeof verts + sizeof idx);
  std::memcpy(buffer.data.data(), verts, sizeof verts);
  std::memcpy(buffer.data.data() + sizeof verts, idx, sizeof idx);
  model.buffers.push_back(buffer);
  tinygltf::BufferView pv, iv;
  pv.buffer = 0, pv.byteOffset = 0, pv.byteLength = sizeof verts, pv.byteStride = 16;
  iv.buffer = 0, iv.byteOffset = sizeof verts, iv.byteLength = sizeof idx;
  model.bufferViews = {pv, iv};
  tinygltf::Accessor pa, ia;
  pa.bufferView = 0, pa.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT, pa.type = TINYGLTF_TYPE_VEC3, pa.count = 4;
  ia.bufferView = 1, ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, ia.type = TINYGLTF_TYPE_SCALAR,
  ia.count = 6;
  model.accessors = {pa, ia};
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = 0;
  prim.indices = 1;
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);
  tinygltf::Node root, bone;
  root.name = "arm_root";
  root.scale = {2, 2, 2};
  root.children = {1};
  bone.name = "humerus_mesh";
  bone.mesh = 0;
  bone.translation = {1, 2, 3};
  model.nodes = {root, bone};

  f.manifest["bones"][3] = {{"name", "Humerus"}, {"joint", "upperarm_r"}, {"gltf_nodes", {"humerus_mesh"}}};
  const aiw::Anatomy a = f.load();
  const auto& h = a.bones[bone_index(a, "Humerus")];
  REQUIRE(h.mesh.triangles.size() == 2);
  REQUIRE(h.mesh.positions.size() == 4);
  CHECK(h.mesh.triangles[1] == glm::uvec3(0, 2, 3));
  // world = scale 2 * translate (1,2,3); no mm scaling for glTF nodes
  CHECK(h.mesh.positions[2].x == Approx(4.0));
  CHECK(h.mesh.positions[2].y == Approx(6.0));
  CHECK(h.mesh.positions[2].z == Approx(6.0));
  CHECK(h.source == "gltf node 'humerus_mesh'");

  SECTION("a node name that is not in the glTF is an error listing similar nodes") {
    f.manifest["bones"][3]["gltf_nodes"] = {"humerus"};
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Humerus'"));
    CHECK(contains(msg, "humerus_mesh"));
  }
  SECTION("a node without a mesh is an error") {
    f.manifest["bones"][3]["gltf_nodes"] = {"arm_root"};
    CHECK(contains(f.load_error(), "no mesh"));
  }
  SECTION("an accessor past the end of its buffer is an error") {
    model.accessors[0].count = 5;
    CHECK(contains(f.load_error(), "past the end"));
  }
}

TEST_CASE("anatomy manifest: // comments and '_' keys are allowed", "[anatomy]") {
  Fixture f;
  f.manifest["_note"] = "free text";
  f.manifest["bones"][0]["_why"] = "ribs and vertebrae";
  const std::string text = "// anatomy of the right shoulder\n" + f.manifest.dump(2);
  const aiw::Anatomy a = aiw::load_anatomy(f.write_manifest(text), f.doc);
  CHECK(a.bones.size() == 4);
}

TEST_CASE("anatomy manifest: each bad input throws an Input error naming the entry", "[anatomy]") {
  Fixture f;
  SECTION("unknown bone in beta.values") {
    f.manifest["beta"]["values"] = {{"Scapla", {{"Trapezius", 1}}}};
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Scapla'"));
    CHECK(contains(msg, "Scapula"));  // the known names are listed
  }
  SECTION("a muscle given where a bone belongs in beta.values") {
    f.manifest["beta"]["values"] = {{"Trapezius", {{"Scapula", 1}}}};
    CHECK(contains(f.load_error(), "bone first"));
  }
  SECTION("unknown muscle in beta.values") {
    f.manifest["beta"]["values"] = {{"Scapula", {{"Supraspinatus", 1}}}};
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Supraspinatus'"));
    CHECK(contains(msg, "Infraspinatus"));
  }
  SECTION("missing mesh file") {
    f.manifest["bones"][2]["meshes"] = {"bones/scapula_typo.obj"};
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Scapula'"));
    CHECK(contains(msg, "scapula_typo.obj"));
  }
  SECTION("an OBJ error is wrapped with the entry name") {
    f.dir.write("bones/scapula.obj", "v 0 0 0\nv 1 0 zero\n");
    const auto msg = f.load_error();
    CHECK(contains(msg, "bones[2] 'Scapula'"));
    CHECK(contains(msg, "scapula.obj:2:"));
  }
  SECTION("negative beta") {
    f.manifest["beta"]["values"] = {{"Scapula", {{"Trapezius", -1}}}};
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Scapula' 'Trapezius'"));
    CHECK(contains(msg, ">= 0"));
  }
  SECTION("non-numeric beta") {
    f.manifest["beta"]["values"] = {{"Scapula", {{"Trapezius", "1"}}}};
    CHECK(contains(f.load_error(), "'Trapezius'"));
    f.manifest["beta"]["values"] = {{"Scapula", {{"Trapezius", nullptr}}}};
    CHECK(contains(f.load_error(), "'Trapezius'"));
    f.manifest["beta"]["values"] = {{"Scapula", {{"Trapezius", true}}}};
    CHECK(contains(f.load_error(), "'Trapezius'"));
  }
  SECTION("infinite beta") {
    const std::string text = "{\"aiw_anatomy\": 1, \"units\": \"mm\", \"bones\": " + f.manifest["bones"].dump() +
                             ", \"muscles\": " + f.manifest["muscles"].dump() +
                             ", \"beta\": {\"values\": {\"Scapula\": {\"Trapezius\": 1e999}}}}";
    // The JSON parser itself rejects the overflow; NaN and Infinity are not JSON at all.
    CHECK(contains(input_error([&] { aiw::load_anatomy(f.write_manifest(text), f.doc); }), "1e999"));
    const std::string nan = "{\"aiw_anatomy\": 1, \"beta\": {\"values\": {\"Scapula\": {\"Trapezius\": NaN}}}}";
    CHECK(contains(input_error([&] { aiw::load_anatomy(f.write_manifest(nan), f.doc); }), "not valid JSON"));
  }
  SECTION("unknown joint, with similar names listed") {
    f.manifest["bones"][3]["joint"] = "UpperArm";
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Humerus'"));
    CHECK(contains(msg, "'UpperArm'"));
    CHECK(contains(msg, "upperarm_r"));
    CHECK(contains(msg, "upperarm_l"));
  }
  SECTION("a joint used by two bones") {
    f.manifest["bones"][3]["joint"] = "shoulder_r";
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Humerus'"));
    CHECK(contains(msg, "'Scapula'"));
  }
  SECTION("duplicate bone names") {
    f.manifest["bones"][3]["name"] = "scapula";
    CHECK(contains(f.load_error(), "'scapula'"));
  }
  SECTION("a muscle named like a bone") {
    f.manifest["muscles"][0]["name"] = "Humerus";
    CHECK(contains(f.load_error(), "muscles[0] 'Humerus'"));
  }
  SECTION("duplicate muscle names that differ only in separators") {
    f.manifest["muscles"][3]["name"] = "lateral_deltoid";
    const auto msg = f.load_error();
    CHECK(contains(msg, "'lateral_deltoid'"));
    CHECK(contains(msg, "'Lateral deltoid'"));
  }
  SECTION("unknown top-level key") {
    f.manifest["muscels"] = json::array();
    CHECK(contains(f.load_error(), "'muscels'"));
  }
  SECTION("unknown key in an entry") {
    f.manifest["bones"][1]["jiont"] = "x";
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Clavicle'"));
    CHECK(contains(msg, "'jiont'"));
  }
  SECTION("bad JSON, with the parser's position") {
    const std::string path = f.write_manifest("{\n  \"aiw_anatomy\": 1,\n  \"units\": \"mm\"\n  \"bones\": []\n}\n");
    const auto msg = input_error([&] { aiw::load_anatomy(path, f.doc); });
    CHECK(contains(msg, "not valid JSON"));
    CHECK(contains(msg, "line 4"));
  }
  SECTION("wrong version") {
    f.manifest["aiw_anatomy"] = 2;
    CHECK(contains(f.load_error(), "aiw_anatomy"));
  }
  SECTION("missing version") {
    f.manifest.erase("aiw_anatomy");
    CHECK(contains(f.load_error(), "aiw_anatomy"));
  }
  SECTION("missing units for OBJ meshes") {
    f.manifest.erase("units");
    CHECK(contains(f.load_error(), "units"));
  }
  SECTION("unknown unit") {
    f.manifest["units"] = "inch";
    CHECK(contains(f.load_error(), "'inch'"));
  }
  SECTION("missing joint") {
    f.manifest["bones"][2].erase("joint");
    const auto msg = f.load_error();
    CHECK(contains(msg, "'Scapula'"));
    CHECK(contains(msg, "'joint'"));
  }
  SECTION("missing name") {
    f.manifest["muscles"][2].erase("name");
    CHECK(contains(f.load_error(), "muscles[2]"));
  }
  SECTION("an entry without meshes") {
    f.manifest["muscles"][1].erase("meshes");
    CHECK(contains(f.load_error(), "'Trapezius'"));
  }
  SECTION("unknown preset") {
    f.manifest["beta"]["preset"] = "seed-table-2";
    const auto msg = f.load_error();
    CHECK(contains(msg, "'seed-table-2'"));
    CHECK(contains(msg, "seed-table-1"));
  }
  SECTION("a rotation that is not a unit quaternion") {
    f.manifest["transform"] = {{"rotation", {0, 0, 1, 1}}};
    CHECK(contains(f.load_error(), "transform.rotation"));
  }
  SECTION("a matrix and a translation together") {
    f.manifest["transform"] = {{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}},
                               {"translation", {0, 0, 0}}};
    CHECK(contains(f.load_error(), "transform"));
  }
  SECTION("a missing manifest") {
    const auto path = (f.dir.path / "none.json").string();
    CHECK(contains(input_error([&] { aiw::load_anatomy(path, f.doc); }), "none.json"));
  }
}

TEST_CASE("anatomy manifest: a mesh far outside the skin gives a warning about units", "[anatomy]") {
  Fixture f;
  aiw::SkinnedPrimitive prim;
  prim.skin = 0;
  prim.positions = {{-0.5f, 0.0f, -0.3f}, {0.5f, 1.8f, 0.3f}};
  f.doc.primitives.push_back(prim);
  f.manifest["units"] = "m";  // wrong: the files are mm, so everything lands 1000x too far
  const aiw::Anatomy a = f.load();
  bool warned = false;
  for (const auto& w : a.warnings) warned = warned || (contains(w, "'Thorax'") && contains(w, "units"));
  CHECK(warned);
}
