// aiw_bench: times every stage of a bind (median of several runs, after one warm-up run) for a set of
// models and resolutions, on the CPU reference path and/or the Vulkan device, and prints a markdown
// table (and JSON with --json FILE: {"rows": [...], "slopes": [...]}). With both paths it adds the
// GPU/CPU ratio of the distance stage and of the whole bind; with several resolutions, the log-log
// slope of time against resolution per stage (voxel count grows as resolution^3).
//
// usage: aiw_bench [--runs N] [--resolutions 128,256,384] [--device cpu|gpu|both] [--threads T]
//                  [--json FILE] MODEL.glb...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "gpu/vk_context.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/bind.hpp"

using namespace aiw;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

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

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3, threads = 0;
  std::vector<int> resolutions = {128, 256, 384};
  std::string json_path, device = "cpu";
  std::vector<std::string> models;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::stoi(argv[++i]);
    else if (a == "--resolutions" && i + 1 < argc) resolutions = parse_list(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::stoi(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a == "--device" && i + 1 < argc) device = argv[++i];
    else if (a == "-h" || a == "--help") {
      std::puts("usage: aiw_bench [--runs N] [--resolutions 128,256,384] [--device cpu|gpu|both] [--threads T] "
                "[--json FILE] MODEL...");
      return 0;
    } else models.push_back(a);
  }
  if (models.empty()) {
    std::fprintf(stderr, "aiw_bench: name at least one model (.glb/.gltf)\n");
    return 2;
  }
  const std::vector<std::string> order = {"weld vertices",    "voxelize skin",  "build voxel graph",
                                          "bones from the skeleton", "sample voxels of the vertices",
                                          "anatomic distance", "weights"};
  nlohmann::json all = nlohmann::json::array();
  if (device != "cpu" && device != "gpu" && device != "both") {
    std::fprintf(stderr, "aiw_bench: --device is cpu, gpu or both\n");
    return 2;
  }
  std::unique_ptr<VulkanContext> ctx;
  if (device != "cpu") {
    try {
      ctx = std::make_unique<VulkanContext>();
    } catch (const Error& e) {
      std::fprintf(stderr, "aiw_bench: %s\n", e.what());
      return e.exit_code();
    }
    std::printf("Vulkan device: %s (%s), %s\n\n", ctx->info().name.c_str(), ctx->info().type.c_str(),
                ctx->info().driver.c_str());
  }
  std::vector<std::string> paths;
  if (device != "gpu") paths.push_back("cpu");
  if (device != "cpu") paths.push_back("gpu");
  std::printf("| model | res | path | grid | traversable | bones |");
  for (const auto& k : order) std::printf(" %s (s) |", k.c_str());
  std::printf(" bind total (s) |\n|---|---|---|---|---|---|");
  for (size_t i = 0; i < order.size(); ++i) std::printf("---|");
  std::printf("---|\n");
  try {
    for (const auto& path : models) {
      const GltfDocument doc = load_gltf(path);
      for (int res : resolutions) {
       std::map<std::string, double> cpu_ref;  // stage -> median on the CPU, for ratios
       for (const std::string& path_kind : paths) {
        BindOptions opt;
        opt.resolution = res;
        opt.threads = threads;
        opt.gpu = path_kind == "gpu" ? ctx.get() : nullptr;
        std::map<std::string, std::vector<double>> times;
        std::vector<double> totals;
        nlohmann::json report;
        for (int r = -1; r < runs; ++r) {  // run -1 is the warm-up (pipeline JIT, caches)
          Progress progress(false);
          const auto t0 = std::chrono::steady_clock::now();
          BindResult result = bind(doc, nullptr, opt, progress);
          const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (r < 0) continue;
          totals.push_back(total);
          std::map<std::string, double> sum;
          for (const auto& [name, s] : progress.timings()) sum[stage_key(name)] += s;
          for (const auto& [k, s] : sum) times[k].push_back(s);
          report = result.report;
        }
        const auto& skin0 = report["skins"][0];
        const auto dims = skin0["grid"]["dims"];
        long traversable = 0, bones = 0;
        for (const auto& s : report["skins"]) {
          traversable += s["voxels"]["traversable"].get<long>();
          bones += long(s["bones"].size());
        }
        const std::string name = std::filesystem::path(path).stem().string();
        std::printf("| %s | %d | %s | %dx%dx%d | %ld | %ld |", name.c_str(), res, path_kind.c_str(), dims[0].get<int>(),
                    dims[1].get<int>(), dims[2].get<int>(), traversable, bones);
        nlohmann::json row = {{"model", name}, {"resolution", res}, {"path", path_kind}, {"runs", runs},
                              {"traversable_voxels", traversable}, {"bones", bones}, {"grid", dims}};
        if (path_kind == "gpu") row["distance_stats"] = report["skins"][0]["distance"];
        for (const auto& k : order) {
          const double m = times.count(k) ? median(times[k]) : 0.0;
          std::printf(" %.3f |", m);
          row["stages"][k] = {{"median_s", m},
                              {"min_s", times.count(k) ? *std::min_element(times[k].begin(), times[k].end()) : 0.0},
                              {"max_s", times.count(k) ? *std::max_element(times[k].begin(), times[k].end()) : 0.0}};
        }
        std::printf(" %.3f |\n", median(totals));
        std::fflush(stdout);
        row["bind_total_median_s"] = median(totals);
        if (path_kind == "cpu") {
          cpu_ref["anatomic distance"] = times.count("anatomic distance") ? median(times["anatomic distance"]) : 0.0;
          cpu_ref["total"] = median(totals);
        } else if (cpu_ref.count("total")) {
          row["gpu_over_cpu_speedup"] = {
              {"anatomic_distance", cpu_ref["anatomic distance"] / std::max(1e-9, median(times["anatomic distance"]))},
              {"bind_total", cpu_ref["total"] / std::max(1e-9, median(totals))}};
        }
        all.push_back(row);
       }
      }
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "aiw_bench: %s\n", e.what());
    return e.exit_code();
  }
  // Scaling: least-squares slope of log(time) against log(resolution), per model, path and stage. A
  // stage whose cost follows the voxel count has a slope near 3; voxels x path length would be near 4.
  nlohmann::json out = nlohmann::json::object();
  if (resolutions.size() >= 2) {
    std::printf("\nlog-log slope of time against resolution (%d to %d):\n\n| model | path | distance | voxelize skin | bind total |\n|---|---|---|---|---|\n",
                resolutions.front(), resolutions.back());
    nlohmann::json slopes = nlohmann::json::array();
    std::map<std::pair<std::string, std::string>, std::vector<const nlohmann::json*>> series;
    for (const auto& row : all) series[{row["model"].get<std::string>(), row["path"].get<std::string>()}].push_back(&row);
    for (const auto& [key, rows] : series) {
      auto slope = [&](const std::function<double(const nlohmann::json&)>& t) {
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        const double n = double(rows.size());
        for (const auto* r : rows) {
          const double x = std::log((*r)["resolution"].get<double>()), y = std::log(std::max(1e-6, t(*r)));
          sx += x, sy += y, sxx += x * x, sxy += x * y;
        }
        return (n * sxy - sx * sy) / std::max(1e-12, n * sxx - sx * sx);
      };
      const double d = slope([](const nlohmann::json& r) { return r["stages"]["anatomic distance"]["median_s"].get<double>(); });
      const double v = slope([](const nlohmann::json& r) { return r["stages"]["voxelize skin"]["median_s"].get<double>(); });
      const double b = slope([](const nlohmann::json& r) { return r["bind_total_median_s"].get<double>(); });
      std::printf("| %s | %s | %.2f | %.2f | %.2f |\n", key.first.c_str(), key.second.c_str(), d, v, b);
      slopes.push_back({{"model", key.first}, {"path", key.second}, {"anatomic_distance", d}, {"voxelize_skin", v},
                        {"bind_total", b}});
    }
    out["slopes"] = slopes;
  }
  out["rows"] = all;
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
