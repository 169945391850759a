// The BodyParts3D shoulder example (examples/shoulder/) and the tools that made it: marching
// tetrahedra, the quadric decimator, the convex hull, `aiw wrap`, the joint rules, and the end-to-end
// claim of the seed's Figure 3 (AIW gives the skin over the scapula to the scapula; GVB does not).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "anatomy/convex_hull.hpp"
#include "anatomy/decimate.hpp"
#include "anatomy/isosurface.hpp"
#include "anatomy/manifest_meshes.hpp"
#include "anatomy/mesh_measure.hpp"
#include "anatomy/mesh_query.hpp"
#include "anatomy/mesh_smooth.hpp"
#include "io/gltf_io.hpp"
#include "io/obj_io.hpp"
#include "shoulder.hpp"
#include "test_meshes.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace aiw;

namespace {

const fs::path kExample = fs::path(AIW_SOURCE_DIR) / "examples" / "shoulder";
using test::kPi;

// Samples of the signed distance to a sphere of radius r about the centre of an n^3 block.
std::vector<float> sphere_field(const VoxelBlock& b, double r) {
  std::vector<float> f(b.count());
  const glm::dvec3 c = glm::dvec3(b.dims - 1) / 2.0;
  for (int z = 0; z < b.dims.z; ++z)
    for (int y = 0; y < b.dims.y; ++y)
      for (int x = 0; x < b.dims.x; ++x) f[b.index(x, y, z)] = float(glm::length(glm::dvec3(x, y, z) - c) - r);
  return f;
}

}  // namespace

TEST_CASE("marching tetrahedra turn a sphere's distance field into a closed sphere of the right volume", "[shoulder]") {
  VoxelBlock b;
  b.dims = glm::ivec3(40);
  const TriMesh m = marching_tetrahedra(b, sphere_field(b, 15.0), glm::dvec3(0.0), 1.0);
  const EdgeTopology t = edge_topology(m);
  CHECK(t.closed_manifold());
  CHECK(t.components == 1);
  CHECK(signed_volume(m) == Approx(4.0 / 3.0 * kPi * 15 * 15 * 15).epsilon(0.02));
  CHECK(self_intersections(m).empty());
}

TEST_CASE("the quadric decimator keeps a sphere closed, unflipped and of the same volume", "[shoulder]") {
  VoxelBlock b;
  b.dims = glm::ivec3(40);
  TriMesh dense = marching_tetrahedra(b, sphere_field(b, 15.0), glm::dvec3(0.0), 1.0);
  taubin_smooth(dense, 10);
  const TriMesh m = decimate_quadric(dense, 800);
  CHECK(m.triangles.size() <= 800);
  CHECK(m.triangles.size() >= 700);
  CHECK(edge_topology(m).closed_manifold());
  CHECK(signed_volume(m) == Approx(signed_volume(dense)).epsilon(0.03));
  CHECK(self_intersections(m).empty());
}

TEST_CASE("the convex hull of a cube's corners and inner points is the cube", "[shoulder]") {
  std::vector<glm::dvec3> pts;
  for (int i = 0; i < 8; ++i) pts.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  for (int i = 0; i < 50; ++i) pts.push_back({0.1 + 0.8 * ((i * 37) % 50) / 50.0, 0.5, 0.1 + 0.016 * i});
  const TriMesh hull = convex_hull(pts);
  CHECK(hull.positions.size() == 8);
  CHECK(hull.triangles.size() == 12);
  CHECK(edge_topology(hull).closed_manifold());
  CHECK(signed_volume(hull) == Approx(1.0));
  const TriMesh half = clipped_convex_hull(pts, {1, 0, 0}, 0.5);
  CHECK(signed_volume(half) == Approx(0.5));
}

TEST_CASE("aiw wrap makes a closed offset surface around a cube", "[shoulder]") {
  test::TempDir dir("aiw-wrap");
  const TriMesh cube = test::box_mesh(glm::dvec3(0), glm::dvec3(20));  // 20 mm, outward-facing
  REQUIRE(signed_volume(cube) == Approx(8000.0));
  save_obj(cube, (dir / "cube.obj").string());
  const auto r = test::run_aiw("wrap " + (dir / "cube.obj").string() + " -o " + (dir / "skin.obj").string() +
                               " --offset 4 --close 0 --resolution 64 --triangles 3000 -q");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const TriMesh skin = load_obj((dir / "skin.obj").string());
  CHECK(edge_topology(skin).closed_manifold());
  CHECK(skin.triangles.size() <= 3000);
  // Minkowski sum of the cube and a 4 mm ball: a^3 + 6 a^2 r + 3 pi a r^2 + 4/3 pi r^3.
  const double a = 20, rr = 4;
  CHECK(signed_volume(skin) ==
        Approx(a * a * a + 6 * a * a * rr + 3 * kPi * a * rr * rr + 4.0 / 3.0 * kPi * rr * rr * rr).epsilon(0.06));
  // A bad output name is a usage error.
  CHECK(test::run_aiw("wrap " + (dir / "cube.obj").string() + " -o " + (dir / "skin.glb").string()).exit_code == 2);
}

TEST_CASE("the shoulder example is self-contained, small and credits BodyParts3D", "[shoulder]") {
  const ManifestMeshes mm = load_manifest_meshes((kExample / "shoulder.anatomy.json").string());
  CHECK(mm.anatomy.bones.size() == 5);
  CHECK(mm.anatomy.muscles.size() == 22);
  uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(kExample)) {
    if (!e.is_regular_file()) continue;
    INFO(e.path().string());
    CHECK(e.file_size() < 4u * 1024 * 1024);
    total += e.file_size();
  }
  CHECK(total < 4u * 1000 * 1000);
  const std::string attribution =
      "BodyParts3D, (c) The Database Center for Life Science licensed under CC Attribution-Share Alike 2.1 Japan";
  CHECK(test::read_file(kExample / "README.md").find(attribution) != std::string::npos);
  CHECK(test::read_file(kExample / "LICENSE").find("Attribution") != std::string::npos);
  CHECK(test::read_file(kExample / "bones" / "scapula.obj").find(attribution) != std::string::npos);
}

TEST_CASE("the shoulder skin is one closed manifold without self-intersections, rigged with raise_arm", "[shoulder]") {
  const GltfDocument doc = load_gltf((kExample / "shoulder.glb").string());
  REQUIRE(doc.primitives.size() == 1);
  TriMesh skin;
  skin.positions = doc.primitives[0].positions;
  skin.triangles = doc.primitives[0].triangles;
  const EdgeTopology t = edge_topology(skin);
  CHECK(t.closed_manifold());
  CHECK(t.components == 1);
  CHECK(skin.triangles.size() >= 10000);
  CHECK(skin.triangles.size() <= 30000);
  CHECK(signed_volume(skin) > 0);
  CHECK(self_intersections(skin).empty());
  REQUIRE(doc.skins.size() == 1);
  std::vector<std::string> names;
  for (const auto& j : doc.skins[0].joints) names.push_back(j.name);
  CHECK(names == shoulder::kJointNames);
  REQUIRE(doc.model.animations.size() == 1);
  CHECK(doc.model.animations[0].name == "raise_arm");
}

TEST_CASE("the joint rules put GH in the humeral head, the elbow and wrist below it, SC medial to AC", "[shoulder]") {
  const shoulder::Joints j = shoulder::place_joints(kExample.string());
  CHECK(j.humeral_head_radius > 18);
  CHECK(j.humeral_head_radius < 30);
  CHECK(j.sc.x > j.ac.x + 100);        // the clavicle runs ~13 cm from medial (+X) to lateral (-X)
  CHECK(j.gh.z < j.ac.z);              // the humeral head hangs below the acromion
  CHECK(j.gh.z - j.elbow.z > 250);     // humerus ~28 cm
  CHECK(j.elbow.z - j.wrist.z > 200);  // forearm ~23 cm
  CHECK(j.thorax.x == 0);
  CHECK(j.thorax_end.z - j.thorax.z > 250);  // T12 to T1
}

TEST_CASE("raise_arm abducts 150 degrees with the 2:1 scapulohumeral rhythm", "[shoulder]") {
  const shoulder::RaiseArm a;
  const shoulder::RaiseArmAngles end = shoulder::raise_arm_angles(a, a.duration_s);
  CHECK(end.clavicle + end.scapula + end.humerus == Approx(-150));
  CHECK(end.clavicle + end.scapula == Approx(-50));  // scapulothoracic
  CHECK(end.humerus == Approx(-100));                // glenohumeral
  CHECK(end.clavicle == Approx(-20));
  const shoulder::RaiseArmAngles start = shoulder::raise_arm_angles(a, 0);
  CHECK(start.humerus == 0);
}

TEST_CASE("binding the shoulder, AIW gives the skin over the scapula to the scapula far more than GVB", "[shoulder]") {
  test::TempDir dir("aiw-shoulder");
  const std::string glb = test::shell_quote((kExample / "shoulder.glb").string());
  const std::string manifest = (kExample / "shoulder.anatomy.json").string();
  const std::string gvb = (dir / "gvb.glb").string(), aiw = (dir / "aiw.glb").string();
  const auto r1 = test::run_aiw("bind " + glb + " -o " + gvb + " --resolution 80 -q");
  INFO(r1.output);
  REQUIRE(r1.exit_code == 0);
  const auto r2 =
      test::run_aiw("bind " + glb + " -o " + aiw + " --resolution 80 -q --anatomy " + test::shell_quote(manifest));
  INFO(r2.output);
  REQUIRE(r2.exit_code == 0);
  size_t n_gvb = 0, n_aiw = 0;
  const double w_gvb = shoulder::scapula_weight_over_scapula(gvb, manifest, 15, &n_gvb);
  const double w_aiw = shoulder::scapula_weight_over_scapula(aiw, manifest, 15, &n_aiw);
  INFO("GVB " << w_gvb << " AIW " << w_aiw << " over " << n_aiw << " vertices");
  REQUIRE(n_gvb == n_aiw);
  REQUIRE(n_aiw > 50);
  CHECK(w_aiw > w_gvb);
  CHECK(w_aiw / double(n_aiw) > 0.8);  // AIW: nearly all of it
  CHECK(w_gvb / double(n_gvb) < 0.6);  // GVB: the scapula's bone is the segment AC -> GH, far from its blade
  // And through raise_arm the skin over the scapula keeps its distance to the scapula better with AIW.
  shoulder::MeasureOptions opt;
  opt.manifest = manifest;
  const shoulder::BindMeasures m_gvb = shoulder::measure_bind(gvb, opt), m_aiw = shoulder::measure_bind(aiw, opt);
  CHECK(m_aiw.scapula_gap_rms_mm < m_gvb.scapula_gap_rms_mm);
  CHECK(m_aiw.thorax_drag_rms_mm < m_gvb.thorax_drag_rms_mm);
}
