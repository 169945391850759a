#include "gpu/lbs_gpu.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"
#include "shaders/registry.hpp"
#include "vk/vk_pipeline.hpp"

namespace aiw {

namespace {
struct LbsPush {
  uint32_t count;
  uint32_t matrices;
};
}  // namespace

LbsGpuBuffers skin_positions_normals_gpu_buffers(VulkanContext& ctx, const std::vector<glm::vec3>& rest,
                                                 const std::vector<glm::vec3>& rest_normals,
                                                 const std::vector<std::array<uint16_t, kMaxInfluences>>& joints,
                                                 const std::vector<std::array<float, kMaxInfluences>>& weights,
                                                 const std::vector<glm::dmat4>& skin_matrix, LbsGpuStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n = rest.size();
  if (joints.size() != n || weights.size() != n || (!rest_normals.empty() && rest_normals.size() != n))
    fail(ErrorKind::Internal, "skin_positions_normals_gpu: " + std::to_string(n) + " vertices but " +
                                  std::to_string(joints.size()) + " joint rows, " + std::to_string(weights.size()) +
                                  " weight rows, " + std::to_string(rest_normals.size()) + " normals");
  if (n > 0xFFFFFFFFull) fail(ErrorKind::Internal, "skin_positions_normals_gpu: too many vertices");
  std::vector<glm::vec4> r(n), rn(n, glm::vec4(0.0f));
  static_assert(kMaxInfluences == 8, "shaders/lbs.comp reads a vertex's influences as two uvec4");
  std::vector<glm::uvec4> j(2 * n);
  std::vector<glm::vec4> w(2 * n);
  for (size_t v = 0; v < n; ++v) {
    r[v] = glm::vec4(rest[v], 1.0f);
    if (!rest_normals.empty()) rn[v] = glm::vec4(rest_normals[v], 0.0f);
    for (int k = 0; k < kMaxInfluences; ++k) {
      if (weights[v][k] != 0.0f && joints[v][k] >= skin_matrix.size())
        fail(ErrorKind::Internal, "skin_positions_normals_gpu: vertex " + std::to_string(v) + " uses joint " +
                                      std::to_string(joints[v][k]) + " of " + std::to_string(skin_matrix.size()));
      j[2 * v + k / 4][k % 4] = joints[v][k];
      w[2 * v + k / 4][k % 4] = weights[v][k];
    }
  }
  std::vector<glm::mat4> s(skin_matrix.begin(), skin_matrix.end());
  if (s.empty()) s.push_back(glm::mat4(1.0f));

  LbsGpuBuffers b;
  b.vertices = uint32_t(n);
  const uint64_t vb = std::max<uint64_t>(16, n * 16);
  b.rest = Buffer(ctx, vb, MemoryUse::DeviceLocal, "skinning rest positions");
  b.rest_normals = Buffer(ctx, vb, MemoryUse::DeviceLocal, "skinning rest normals");
  b.joints = Buffer(ctx, 2 * vb, MemoryUse::DeviceLocal, "skinning joints");
  b.weights = Buffer(ctx, 2 * vb, MemoryUse::DeviceLocal, "skinning weights");
  b.skin = Buffer(ctx, s.size() * sizeof(glm::mat4), MemoryUse::DeviceLocal, "skin matrices");
  b.posed = Buffer(ctx, vb, MemoryUse::DeviceLocal, "posed positions");
  b.posed_normals = Buffer(ctx, vb, MemoryUse::DeviceLocal, "posed normals");
  if (n == 0) return b;
  b.rest.upload(r);
  b.rest_normals.upload(rn);
  b.joints.upload(j);
  b.weights.upload(w);
  b.skin.upload(s);

  const ComputePipeline& p = ctx.pipeline(shaders::lbs(), 7, sizeof(LbsPush));
  CommandRecorder rec(ctx);
  const LbsPush push{uint32_t(n), uint32_t(skin_matrix.size())};
  rec.timestamp();
  rec.dispatch(p, {b.rest, b.rest_normals, b.joints, b.weights, b.skin, b.posed, b.posed_normals}, push, n);
  rec.timestamp();
  rec.submit_and_wait();
  if (stats) {
    stats->device_ms = rec.elapsed_ms();
    stats->wall_ms = ms_since(t0);
  }
  return b;
}

SkinnedPositionsNormals download_skinned(const LbsGpuBuffers& b, bool normals) {
  SkinnedPositionsNormals out;
  if (b.vertices == 0) return out;
  const auto p = b.posed.download_vector<glm::vec4>(b.vertices);
  out.positions.resize(b.vertices);
  for (uint32_t v = 0; v < b.vertices; ++v) out.positions[v] = glm::vec3(p[v]);
  if (normals) {
    const auto q = b.posed_normals.download_vector<glm::vec4>(b.vertices);
    out.normals.resize(b.vertices);
    for (uint32_t v = 0; v < b.vertices; ++v) out.normals[v] = glm::vec3(q[v]);
  }
  return out;
}

SkinnedPositionsNormals skin_positions_normals_gpu(VulkanContext& ctx, const std::vector<glm::vec3>& rest,
                                                   const std::vector<glm::vec3>& rest_normals,
                                                   const std::vector<std::array<uint16_t, kMaxInfluences>>& joints,
                                                   const std::vector<std::array<float, kMaxInfluences>>& weights,
                                                   const std::vector<glm::dmat4>& skin_matrix, LbsGpuStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const LbsGpuBuffers b =
      skin_positions_normals_gpu_buffers(ctx, rest, rest_normals, joints, weights, skin_matrix, stats);
  SkinnedPositionsNormals out = download_skinned(b, !rest_normals.empty());
  if (stats) stats->wall_ms = ms_since(t0);
  return out;
}

}  // namespace aiw
