// Tests of GPU linear blend skinning (src/gpu/lbs_gpu.hpp, shaders/lbs.comp) against its CPU twin
// (src/cpu/lbs.hpp): positions to 1e-5 of the bounding-box diagonal, unit normals to 1e-4, on
// random inputs (8 influences, non-uniform scale) and on every bundled rigged model in an animated pose.
// Validation on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "cpu/lbs.hpp"
#include "gpu/lbs_gpu.hpp"
#include "io/gltf_io.hpp"
#include "render/preview.hpp"
#include "rig/posing.hpp"
#include "test_gpu_context.hpp"
#include "test_util.hpp"

#include <glm/gtc/matrix_transform.hpp>

using namespace aiw;

namespace {

double diagonal(const std::vector<glm::vec3>& p) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& v : p) lo = glm::min(lo, glm::dvec3(v)), hi = glm::max(hi, glm::dvec3(v));
  // the diagonal, or for (nearly) a point the distance from the origin
  return p.empty() ? 1.0 : std::max({glm::length(hi - lo), glm::length(hi), glm::length(lo), 1e-12});
}

void check_agree(const SkinnedPositionsNormals& gpu, const SkinnedPositionsNormals& cpu) {
  REQUIRE(gpu.positions.size() == cpu.positions.size());
  REQUIRE(gpu.normals.size() == cpu.normals.size());
  const double diag = diagonal(cpu.positions);
  double worst_p = 0, worst_n = 0;
  for (size_t v = 0; v < cpu.positions.size(); ++v) {
    worst_p = std::max(worst_p, double(glm::length(gpu.positions[v] - cpu.positions[v])) / diag);
    if (!cpu.normals.empty()) worst_n = std::max(worst_n, double(glm::length(gpu.normals[v] - cpu.normals[v])));
  }
  INFO("largest position difference / diagonal " << worst_p << ", largest normal difference " << worst_n);
  CHECK(worst_p < 1e-5);
  CHECK(worst_n < 1e-4);
}

}  // namespace

TEST_CASE("lbs: normals follow the inverse-transpose of the blended matrix", "[lbs]") {
  // One joint scaling x by 2: the plane x + y = 0 becomes 0.5 x + y = 0, its normal (0.5, 1, 0)/|.|.
  const std::vector<glm::dmat4> skin = {glm::scale(glm::dmat4(1.0), glm::dvec3(2, 1, 1)),
                                        glm::rotate(glm::dmat4(1.0), glm::radians(90.0), glm::dvec3(0, 0, 1))};
  const std::vector<glm::vec3> rest = {{1, -1, 0}, {0, 0, 1}};
  const std::vector<glm::vec3> normals = {glm::normalize(glm::vec3(1, 1, 0)), {1, 0, 0}};
  std::vector<std::array<uint16_t, kMaxInfluences>> joints(2, std::array<uint16_t, kMaxInfluences>{});
  std::vector<std::array<float, kMaxInfluences>> weights(2, std::array<float, kMaxInfluences>{});
  weights[0][0] = 1.0f;
  joints[1][0] = 1;
  weights[1][0] = 1.0f;
  const auto r = skin_positions_normals(rest, normals, joints, weights, skin);
  CHECK(glm::length(r.positions[0] - glm::vec3(2, -1, 0)) < 1e-6f);
  CHECK(glm::length(r.normals[0] - glm::normalize(glm::vec3(0.5f, 1, 0))) < 1e-6f);
  CHECK(glm::length(r.normals[1] - glm::vec3(0, 1, 0)) < 1e-6f);  // rigid: the rotation itself
  // Positions agree with skin_positions (cpu/lbs.hpp).
  const auto p = skin_positions(rest, joints, weights, skin);
  for (size_t v = 0; v < rest.size(); ++v) CHECK(glm::length(p[v] - r.positions[v]) < 1e-6f);
}

TEST_CASE("lbs: GPU skinning of positions and normals matches the CPU twin on random inputs", "[gpu][lbs]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int round = 0; round < 3; ++round) {
    const size_t n = round == 0 ? 1 : round == 1 ? 1000 : 20011;  // 20011: not a multiple of the group size
    const size_t joints_count = 1 + rng() % 40;
    std::vector<glm::dmat4> skin(joints_count);
    for (auto& m : skin) {
      glm::dvec3 axis(u(rng), u(rng), u(rng));
      if (glm::length(axis) < 1e-3) axis = {0, 1, 0};
      m = glm::translate(glm::dmat4(1.0), glm::dvec3(u(rng), u(rng), u(rng)) * 3.0) *
          glm::rotate(glm::dmat4(1.0), double(u(rng)) * 1.0, glm::normalize(axis)) *
          glm::scale(glm::dmat4(1.0), glm::dvec3(1.0 + 0.3 * u(rng), 1.0 + 0.3 * u(rng), 1.0 + 0.3 * u(rng)));
    }
    std::vector<glm::vec3> rest(n), normals(n);
    std::vector<std::array<uint16_t, kMaxInfluences>> joints(n);
    std::vector<std::array<float, kMaxInfluences>> weights(n);
    for (size_t v = 0; v < n; ++v) {
      rest[v] = glm::vec3(u(rng), u(rng), u(rng)) * 2.0f;
      normals[v] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.01f));
      float sum = 0;
      const int used = 1 + int(rng() % 8);
      for (int k = 0; k < 8; ++k) {
        joints[v][k] = uint16_t(rng() % joints_count);
        weights[v][k] = k < used ? 0.05f + 0.95f * std::abs(u(rng)) : 0.0f;
        sum += weights[v][k];
      }
      for (int k = 0; k < 8; ++k) weights[v][k] /= sum;
    }
    INFO("vertices " << n << ", joints " << joints_count);
    check_agree(skin_positions_normals_gpu(*ctx, rest, normals, joints, weights, skin),
                skin_positions_normals(rest, normals, joints, weights, skin));
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("lbs: GPU skinning matches the CPU twin on the bundled models in an animated pose", "[gpu][lbs]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  for (const auto& m : test::kRiggedModels) {
    const auto path = test::data_path("rigged/" + m);
    INFO(m);
    REQUIRE(std::filesystem::exists(path));  // bundled: missing means a broken checkout
    const GltfDocument doc = load_gltf(path.string());
    auto pose = rest_pose(doc);
    if (!doc.model.animations.empty()) {
      const auto [t0, t1] = animation_range(doc, 0);
      apply_animation(doc, 0, 0.37 * t0 + 0.63 * t1, pose);
    }
    const auto world = pose_world_matrices(doc, pose);
    for (const auto& p : doc.primitives) {
      if (p.original_influences == 0) continue;
      const auto skin = skin_matrices(doc, p.skin, world);
      const auto normals = vertex_normals(p.positions, p.triangles);
      check_agree(skin_positions_normals_gpu(*ctx, p.positions, normals, p.original_joints, p.original_weights, skin),
                  skin_positions_normals(p.positions, normals, p.original_joints, p.original_weights, skin));
    }
  }
  test::check_validation_clean(*ctx);
}
