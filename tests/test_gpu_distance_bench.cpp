// A hidden timing ([.bench]): the anatomic distance of every bone of CesiumMan, voxelized at 256
// (AIW_BENCH_RESOLUTION to change), by CPU Dijkstra (one thread per core, as pipeline/bind.cpp
// runs it) and by the GPU relaxation (no validation layer; the first GPU call, which creates the
// pipelines, is reported apart), AIW_BENCH_RUNS (5) times each, alternating; AIW_BENCH_NEIGHBORS
// (26) picks the neighbourhood. Requires equal fields.
// Run: aiw_tests "[.bench]"  (prints to stdout)
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "core/grid.hpp"
#include "cpu/anatomic_distance.hpp"
#include "cpu/voxelize.hpp"
#include "gpu/anatomic_distance_gpu.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/sources.hpp"
#include "rig/bind_pose.hpp"
#include "rig/bones.hpp"
#include "test_util.hpp"

using namespace aiw;

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
// CPU time of the whole process (all threads, lavapipe's included), in ms: less sensitive than wall
// time to other processes sharing the cores.
double cpu_ms() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}
}  // namespace

TEST_CASE("gpu distance bench: CesiumMan at 256, every bone, GPU against CPU Dijkstra", "[.bench]") {
  const char* lvp = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";
  if (!std::getenv("VK_DRIVER_FILES") && !std::getenv("VK_ICD_FILENAMES") && std::filesystem::exists(lvp)) {
    ::setenv("VK_DRIVER_FILES", lvp, 1);
    ::setenv("VK_ICD_FILENAMES", lvp, 1);
  }
  const int resolution = std::getenv("AIW_BENCH_RESOLUTION") ? std::atoi(std::getenv("AIW_BENCH_RESOLUTION")) : 256;
  const GltfDocument doc = load_gltf(test::data_path("rigged/khronos-CesiumMan/CesiumMan.glb").string());
  TriMesh mesh;
  for (const auto& p : doc.primitives)
    if (p.skin == 0) mesh.append(TriMesh{p.positions, p.triangles});
  const GridSpec grid = make_grid(mesh.bbox_min(), mesh.bbox_max(), resolution);
  const auto cls = voxelize_skin(grid, mesh);
  MuscleClasses classes;
  const TraversalGraph graph = build_traversal_graph(grid, cls, {}, classes);

  const Skin& skin = doc.skins[0];
  std::vector<std::string> warnings;
  const BindPose pose = joint_bind_positions(skin, glm::length(mesh.bbox_max() - mesh.bbox_min()), warnings);
  const SkeletonBones sk = build_bones(skin, pose, {}, skin_query(graph));
  std::vector<std::vector<uint32_t>> sources;
  for (size_t j = 0; j < skin.joints.size(); ++j)
    if (sk.role[j] == JointRole::Bone) {
      auto s = segment_sources(graph, sk.segments[j]);
      if (!s.empty()) sources.push_back(std::move(s));
    }
  const std::vector<std::vector<std::array<uint32_t, 3>>> costs(sources.size(), class_step_costs(classes, {}));
  const int neighbors = std::getenv("AIW_BENCH_NEIGHBORS") ? std::atoi(std::getenv("AIW_BENCH_NEIGHBORS")) : 26;

  // CPU: one Dijkstra per bone, bones spread over the cores (as pipeline/bind.cpp runs it).
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  DistanceProblem problem;
  problem.graph = &graph;
  problem.neighbors = neighbors;
  problem.class_costs = costs;
  problem.sources = sources;
  auto cpu_solve = [&] {
    std::vector<std::vector<uint32_t>> out(sources.size());
    std::atomic<size_t> next{0};
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        for (size_t b; (b = next++) < sources.size();) {
          out[b] = anatomic_distance_dijkstra(problem, b);
        }
      });
    for (auto& th : pool) th.join();
    return out;
  };
  std::vector<int32_t> samples;  // one voxel in ten, like vertices reading their voxels
  for (size_t i = 0; i < graph.size(); i += 10) samples.push_back(int32_t(i));

  VulkanContext ctx;
  GpuDistanceStats first, stats, sampled_stats;
  const auto t_first = std::chrono::steady_clock::now();
  anatomic_distance_gpu(ctx, problem, &first);
  const double first_ms = ms_since(t_first);

  // Alternate the runs (the cores are shared with other work) and keep the best and the median.
  const int runs = std::getenv("AIW_BENCH_RUNS") ? std::atoi(std::getenv("AIW_BENCH_RUNS")) : 5;
  std::vector<double> cpu_wall, cpu_time, gpu_wall, gpu_time, sampled_wall;
  std::vector<std::vector<uint32_t>> cpu, gpu;
  for (int r = 0; r < runs; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = cpu_ms();
    cpu = cpu_solve();
    cpu_wall.push_back(ms_since(t0));
    cpu_time.push_back(cpu_ms() - c0);
    t0 = std::chrono::steady_clock::now();
    c0 = cpu_ms();
    gpu = anatomic_distance_gpu(ctx, problem, &stats);
    gpu_wall.push_back(ms_since(t0));
    gpu_time.push_back(cpu_ms() - c0);
    t0 = std::chrono::steady_clock::now();
    anatomic_distance_gpu_sampled(ctx, problem, samples, &sampled_stats);
    sampled_wall.push_back(ms_since(t0));
  }
  auto best = [](std::vector<double> v) { return *std::min_element(v.begin(), v.end()); };
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };

  double mean_active = 0;
  for (uint32_t a : stats.active_per_pass) mean_active += a;
  mean_active /= std::max<size_t>(1, stats.active_per_pass.size());
  std::cout << "device: " << ctx.info().summary() << "grid " << grid.dims.x << "x" << grid.dims.y << "x" << grid.dims.z
            << " (resolution " << resolution << "), " << graph.size() << " traversable voxels, " << sources.size()
            << " bones, " << neighbors << " neighbours; best / median of " << runs << " runs\n"
            << "CPU Dijkstra, " << threads << " threads: " << best(cpu_wall) << " / " << median(cpu_wall)
            << " ms wall, " << best(cpu_time) << " / " << median(cpu_time) << " ms CPU time\n"
            << "GPU full fields: " << best(gpu_wall) << " / " << median(gpu_wall) << " ms wall, " << best(gpu_time)
            << " / " << median(gpu_time) << " ms CPU time (first call, with pipeline creation: " << first_ms << " ms)\n"
            << "GPU sampled at " << samples.size() << " voxels: " << best(sampled_wall) << " / " << median(sampled_wall)
            << " ms wall\n"
            << "GPU last run: " << stats.summary() << "\n"
            << "GPU last run: mean active (brick, bone) entries per pass " << mean_active << ", voxel updates/s "
            << double(stats.voxel_updates) / (stats.device_ms * 1e-3) << ", brick visits per brick per bone "
            << double(stats.brick_visits) / (double(stats.bricks) * double(sources.size())) << "\n";
  REQUIRE(gpu == cpu);
}
