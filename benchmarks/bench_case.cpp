#include "bench_case.hpp"

#include <chrono>
#include <map>

#include "bench_stats.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "cpu/lbs.hpp"
#include "gpu/lbs_gpu.hpp"
#include "pipeline/bind.hpp"
#include "rig/posing.hpp"
#include "vk/vk_context.hpp"

namespace aiw::bench {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// "skin 0 'x': voxelize skin at 31x101x132" -> "voxelize skin"
std::string stage_key(const std::string& name) {
  std::string s = name;
  const size_t colon = s.find(": ");
  if (colon != std::string::npos) s = s.substr(colon + 2);
  for (const char* cut : {" at ", " for ", " ("}) {
    const size_t p = s.find(cut);
    if (p != std::string::npos) s = s.substr(0, p);
  }
  return s;
}

nlohmann::json spread_json(const std::vector<double>& samples) {
  const Spread s = spread_of(samples);
  return {{"median_s", s.median}, {"min_s", s.min}, {"max_s", s.max}, {"spread", s.relative()}};
}

// The skinning inputs of every bound primitive in one pose: the first animation half-way through
// (the preview's pose), else the rest pose.
struct LbsInput {
  std::vector<std::vector<glm::vec3>> normals;
  std::vector<std::vector<glm::dmat4>> matrices;  // per primitive (its skin's)
  size_t vertices = 0;
};
LbsInput lbs_input(const GltfDocument& doc) {
  std::vector<NodePose> pose = rest_pose(doc);
  if (!doc.model.animations.empty()) {
    const auto [t0, t1] = animation_range(doc, 0);
    apply_animation(doc, 0, 0.5 * (t0 + t1), pose);
  }
  const std::vector<glm::dmat4> world = pose_world_matrices(doc, pose);
  std::map<int, std::vector<glm::dmat4>> per_skin;
  LbsInput in;
  for (const SkinnedPrimitive& p : doc.primitives) {
    if (!per_skin.count(p.skin)) per_skin[p.skin] = skin_matrices(doc, p.skin, world);
    in.matrices.push_back(per_skin[p.skin]);
    in.normals.push_back(vertex_normals(p.positions, p.triangles));
    in.vertices += p.positions.size();
  }
  return in;
}

// Skins every primitive with the bound influences `samples` times after a warm-up; seconds per
// skinning of the whole mesh (and, on the device, the kernels' timestamped milliseconds).
void time_lbs(const CaseSpec& spec, const std::vector<PrimitiveInfluences>& influences, int samples,
              std::vector<double>& wall_s, std::vector<double>& device_ms) {
  const GltfDocument& doc = *spec.doc;
  const LbsInput in = lbs_input(doc);
  for (int r = -1; r < samples; ++r) {
    double dev = 0;
    const auto t0 = Clock::now();
    for (size_t i = 0; i < doc.primitives.size(); ++i) {
      const SkinnedPrimitive& p = doc.primitives[i];
      if (p.positions.empty()) continue;
      if (spec.gpu) {
        LbsGpuStats st;
        const SkinnedPositionsNormals out = skin_positions_normals_gpu(
            *spec.gpu, p.positions, in.normals[i], influences[i].joints, influences[i].weights, in.matrices[i], &st);
        dev += st.device_ms;
      } else {
        const SkinnedPositionsNormals out = skin_positions_normals(p.positions, in.normals[i], influences[i].joints,
                                                                   influences[i].weights, in.matrices[i]);
      }
    }
    if (r < 0) continue;
    wall_s.push_back(seconds_since(t0));
    device_ms.push_back(dev);
  }
}

}  // namespace

const std::vector<std::string>& stage_names() {
  static const std::vector<std::string> names = {"weld vertices",
                                                 "voxelize skin",
                                                 "voxelize anatomy",
                                                 "build voxel graph",
                                                 "bones from the skeleton",
                                                 "sample voxels of the vertices",
                                                 "anatomic distance",
                                                 "weights",
                                                 "LBS"};
  return names;
}

nlohmann::json run_case(const CaseSpec& spec, const std::function<void(const std::string&)>& say) {
  const std::string path = spec.gpu ? "gpu" : "cpu";
  nlohmann::json row = {{"model", spec.name},
                        {"mode", spec.anatomy ? "AIW" : "GVB"},
                        {"resolution", spec.resolution},
                        {"path", path},
                        {"runs", spec.runs}};
  BindOptions opt;
  opt.resolution = spec.resolution;
  opt.threads = spec.threads;
  opt.gpu = spec.gpu;
  opt.candidates = spec.candidates;
  opt.joints = spec.joints;
  row["candidates"] = spec.candidates;

  const bool host_reset = reset_peak_resident();
  if (spec.gpu) spec.gpu->reset_peak_allocated();
  std::map<std::string, std::vector<double>> stage_s, stage_device_ms;
  std::vector<double> totals;
  BindResult last;
  try {
    for (int r = -1; r < spec.runs; ++r) {  // run -1 is the warm-up (pipelines, caches, page faults)
      say(spec.name + " at " + std::to_string(spec.resolution) + " on the " + (spec.gpu ? "Vulkan device" : "CPU") +
          ": " +
          (r < 0 ? std::string("warm-up") : "run " + std::to_string(r + 1) + " of " + std::to_string(spec.runs)));
      Progress progress(false);
      const auto t0 = Clock::now();
      BindResult result = bind(*spec.doc, spec.anatomy, opt, progress);
      const double total = seconds_since(t0);
      if (r < 0) continue;
      totals.push_back(total);
      std::map<std::string, double> sum, dev;
      for (const auto& [name, s] : progress.timings()) sum[stage_key(name)] += s;
      for (const auto& skin : result.report["skins"])
        if (skin.contains("device_ms"))
          for (const auto& [k, v] : skin["device_ms"].items()) dev[k] += v.get<double>();
      for (const auto& [k, s] : sum) stage_s[k].push_back(s);
      for (const auto& [k, ms] : dev) stage_device_ms[k].push_back(ms);
      last = std::move(result);
    }
    std::vector<double> lbs_ms;
    time_lbs(spec, last.influences, std::max(spec.runs, 5), stage_s["LBS"], lbs_ms);
    if (spec.gpu) stage_device_ms["LBS"] = lbs_ms;
  } catch (const Error& e) {
    if (!spec.gpu || e.kind() != ErrorKind::Device) throw;
    row["skipped"] = e.what();
    return row;
  }

  // Sizes and work counters (the same on every run).
  long total_voxels = 0, traversable = 0, bones = 0, settled = 0;
  nlohmann::json grids = nlohmann::json::array();
  uint64_t passes = 0, visits = 0, updates = 0;
  for (const auto& s : last.report["skins"]) {
    grids.push_back(s["grid"]["dims"]);
    total_voxels += s["voxels"]["total"].get<long>();
    traversable += s["voxels"]["traversable"].get<long>();
    bones += long(s["bones"].size());
    for (const auto& b : s["bones"])
      if (b["reached_voxels"].is_number()) settled += b["reached_voxels"].get<long>();
    const auto& d = s["distance"];
    passes += d.value("passes", uint64_t(0));
    visits += d.value("brick_visits", uint64_t(0));
    updates += d.value("voxel_updates", uint64_t(0));
  }
  size_t vertices = 0;
  for (const auto& p : spec.doc->primitives) vertices += p.positions.size();
  row["grids"] = grids;
  row["voxels"] = {{"total", total_voxels}, {"traversable", traversable}};
  row["bones"] = bones;
  row["vertices"] = vertices;

  for (const auto& k : stage_names())
    if (stage_s.count(k)) {
      row["stages"][k] = spread_json(stage_s[k]);
      if (stage_device_ms.count(k)) row["stages"][k]["device_ms"] = spread_of(stage_device_ms[k]).median;
    }
  row["bind_total"] = spread_json(totals);

  const double distance_s = stage_s.count("anatomic distance") ? spread_of(stage_s["anatomic distance"]).median : 0.0;
  nlohmann::json dist;
  if (spec.gpu) {
    const double device_ms =
        stage_device_ms.count("anatomic distance") ? spread_of(stage_device_ms["anatomic distance"]).median : 0.0;
    const double bytes = kModelBytesPerVisit * double(visits) + kModelBytesPerUpdate * double(updates);
    dist = {{"passes", passes},
            {"brick_visits", visits},
            {"voxel_updates", updates},
            {"updates_per_s", device_ms > 0 ? double(updates) / (device_ms * 1e-3) : 0.0},
            {"model_bytes", bytes},
            {"model_bytes_per_pass", passes ? bytes / double(passes) : 0.0},
            {"achieved_gbps", device_ms > 0 ? bytes / (device_ms * 1e-3) / 1e9 : 0.0}};
  } else {
    // Dijkstra settles each reached voxel of each bone once: its "updates" (the K-nearest solve: each
    // voxel's labels, which reached_voxels then counts).
    dist = {{"voxels_settled", settled}, {"updates_per_s", distance_s > 0 ? double(settled) / distance_s : 0.0}};
  }
  row["distance"] = dist;
  row["memory"] = {{"peak_host_bytes", peak_resident_now()},
                   {"peak_host_since", host_reset ? "case start" : "process start"}};
  if (spec.gpu) row["memory"]["peak_device_bytes"] = spec.gpu->peak_allocated_bytes();
  return row;
}

}  // namespace aiw::bench
