#include "gpu/weights_gpu.hpp"

#include <chrono>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"
#include "cpu/anatomic_distance.hpp"
#include "shaders/registry.hpp"
#include "vk/vk_buffer.hpp"
#include "vk/vk_pipeline.hpp"

namespace aiw {
namespace {

struct Push {
  double alpha, prune, min_distance, units;
  uint32_t vertices, bones, k, pad;
};
static_assert(sizeof(Push) == 48, "push constants must match shaders/weights_topk.comp");

// The output record of shaders/weights_topk.comp: kWeightRecordWords per vertex (core/shared_constants.h).
constexpr uint32_t kWordsPerVertex = kWeightRecordWords;

}  // namespace

std::vector<VertexWeights> weights_from_distances_gpu(VulkanContext& ctx, const std::vector<uint32_t>& distances,
                                                      const std::vector<double>& offsets, int bones,
                                                      const WeightOptions& o, GpuWeightsStats* stats,
                                                      const std::vector<double>& tail) {
  const auto t0 = std::chrono::steady_clock::now();
  check_weight_options(o, bones);
  if (!ctx.info().shader_float64)
    fail(ErrorKind::Device, ctx.info().name + " has no 64-bit floats (shaderFloat64), which the GPU weights need");
  const size_t nv = offsets.size();
  if (distances.size() != nv * size_t(bones)) fail(ErrorKind::Internal, "distance table has the wrong size");
  if (!tail.empty() && tail.size() != nv) fail(ErrorKind::Internal, "weights: tail has the wrong size");
  std::vector<VertexWeights> out(nv);
  if (nv == 0) return out;
  Buffer dist(ctx, distances.size() * 4, MemoryUse::DeviceLocal, "distances at the vertices");
  Buffer offs(ctx, nv * 8, MemoryUse::DeviceLocal, "vertex offsets");
  Buffer result(ctx, nv * kWordsPerVertex * 4, MemoryUse::DeviceLocal, "weights");
  Buffer tails(ctx, nv * 8, MemoryUse::DeviceLocal, "weights of the bones beyond the candidates");
  dist.upload(distances);
  offs.upload(offsets);
  tails.upload(tail.empty() ? std::vector<double>(nv, 0.0) : tail);
  const ComputePipeline& pipe = ctx.pipeline(shaders::weights_topk(), 4, sizeof(Push));
  Push push{o.alpha,      o.prune,         kMinWeightDistance,         double(kDistanceUnits),
            uint32_t(nv), uint32_t(bones), uint32_t(o.max_influences), 0};
  CommandRecorder rec(ctx);
  rec.timestamp();
  rec.dispatch(pipe, {dist, offs, result, tails}, push, nv);
  rec.timestamp();
  rec.submit_and_wait();
  if (stats) stats->device_ms = rec.elapsed_ms();
  const std::vector<uint32_t> words = result.download_vector<uint32_t>(nv * kWordsPerVertex);
  std::vector<size_t> unreached;
  for (size_t v = 0; v < nv; ++v) {
    const uint32_t* w = &words[v * kWordsPerVertex];
    VertexWeights& vw = out[v];
    vw.count = int(w[0]);
    for (int i = 0; i < kMaxInfluences; ++i) {
      vw.bone[i] = uint16_t(w[kWeightRecordBones + i]);
      std::memcpy(&vw.weight[i], &w[kWeightRecordWeights + i], 4);
    }
    if (vw.count == 0) unreached.push_back(v);
  }
  if (!unreached.empty()) fail_unreached_vertices(unreached);
  if (stats) stats->wall_ms = ms_since(t0);
  return out;
}

}  // namespace aiw
