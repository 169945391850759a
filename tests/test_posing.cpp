// Tests of poses: glTF animation sampling (linear with slerp, step), pose files, and skin matrices
// reproducing the bind mesh in the rest pose.
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <glm/gtc/quaternion.hpp>

#include "core/error.hpp"
#include "cpu/lbs.hpp"
#include "rig/posing.hpp"
#include "test_util.hpp"

using namespace aiw;

namespace {

// A document with one node and one animation rotating it from identity to 90 degrees about z over [0, 2] s.
GltfDocument animated_doc(const std::string& interpolation) {
  GltfDocument doc;
  doc.path = "test.gltf";
  tinygltf::Model& m = doc.model;
  m.nodes.resize(1);
  m.nodes[0].name = "spin";
  doc.node_parent = {-1};
  const float times[2] = {0.0f, 2.0f};
  const float s = float(std::sqrt(0.5));
  const float rots[8] = {0, 0, 0, 1, 0, 0, s, s};
  tinygltf::Buffer buf;
  buf.data.resize(sizeof times + sizeof rots);
  std::memcpy(buf.data.data(), times, sizeof times);
  std::memcpy(buf.data.data() + sizeof times, rots, sizeof rots);
  m.buffers.push_back(buf);
  tinygltf::BufferView v0, v1;
  v0.buffer = v1.buffer = 0;
  v0.byteLength = sizeof times;
  v1.byteOffset = sizeof times;
  v1.byteLength = sizeof rots;
  m.bufferViews = {v0, v1};
  tinygltf::Accessor a0, a1;
  a0.bufferView = 0, a0.count = 2, a0.type = TINYGLTF_TYPE_SCALAR, a0.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a1.bufferView = 1, a1.count = 2, a1.type = TINYGLTF_TYPE_VEC4, a1.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  m.accessors = {a0, a1};
  tinygltf::Animation anim;
  anim.name = "spin";
  tinygltf::AnimationSampler sampler;
  sampler.input = 0, sampler.output = 1, sampler.interpolation = interpolation;
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel ch;
  ch.sampler = 0, ch.target_node = 0, ch.target_path = "rotation";
  anim.channels.push_back(ch);
  m.animations.push_back(anim);
  return doc;
}

double z_angle_degrees(const glm::dquat& q) { return glm::degrees(2.0 * std::atan2(q.z, q.w)); }

}  // namespace

TEST_CASE("posing: a linear rotation channel is slerped between keys and clamped outside them", "[posing]") {
  const GltfDocument doc = animated_doc("LINEAR");
  CHECK(find_animation(doc, "spin") == 0);
  CHECK(find_animation(doc, "0") == 0);
  CHECK_THROWS_AS(find_animation(doc, "walk"), Error);
  const auto range = animation_range(doc, 0);
  CHECK(range.first == 0.0);
  CHECK(range.second == 2.0);
  for (double t : {-1.0, 0.0, 0.5, 1.0, 2.0, 5.0}) {
    auto pose = rest_pose(doc);
    apply_animation(doc, 0, t, pose);
    CHECK(z_angle_degrees(pose[0].rotation) == Approx(90.0 * std::clamp(t / 2.0, 0.0, 1.0)).margin(1e-4));
  }
}

TEST_CASE("posing: a step channel holds the previous key", "[posing]") {
  const GltfDocument doc = animated_doc("STEP");
  auto pose = rest_pose(doc);
  apply_animation(doc, 0, 1.9, pose);
  CHECK(z_angle_degrees(pose[0].rotation) == Approx(0.0).margin(1e-6));
  apply_animation(doc, 0, 2.0, pose);
  CHECK(z_angle_degrees(pose[0].rotation) == Approx(90.0).margin(1e-4));
}

TEST_CASE("posing: a pose file rotates named joints and refuses unknown ones", "[posing]") {
  const GltfDocument doc = animated_doc("LINEAR");
  aiw::test::TempDir dir;
  aiw::test::write_file(dir / "pose.json",
                        R"({"aiw_pose": 1, "rotations": {"spin": {"axis": [0,0,1], "degrees": 30}}})");
  auto pose = rest_pose(doc);
  apply_pose_file(doc, (dir / "pose.json").string(), pose);
  CHECK(z_angle_degrees(pose[0].rotation) == Approx(30.0).margin(1e-6));
  aiw::test::write_file(dir / "bad.json", R"({"rotations": {"elbow": {"axis": [0,0,1], "degrees": 30}}})");
  try {
    apply_pose_file(doc, (dir / "bad.json").string(), pose);
    FAIL("expected an error");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("elbow") != std::string::npos);
  }
}

TEST_CASE("posing: the rest pose's skin matrices reproduce the bind mesh of a file whose rest pose is its bind pose",
          "[posing]") {
  const GltfDocument doc = load_gltf(aiw::test::data_path("rigged/khronos-Fox/Fox.glb").string());
  const auto world = pose_world_matrices(doc, rest_pose(doc));
  const auto& p = doc.primitives[0];
  const auto posed =
      skin_positions(p.positions, p.original_joints, p.original_weights, skin_matrices(doc, p.skin, world));
  double worst = 0;
  for (size_t v = 0; v < posed.size(); ++v) worst = std::max(worst, double(glm::length(posed[v] - p.positions[v])));
  CHECK(worst < 1e-3);  // Fox is about 130 units tall
}
