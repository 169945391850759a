// aiw_bench: times every stage of a bind — voxelize, anatomic distance (Eq. 1), weights (Eq. 2) — and
// linear blend skinning of the result, on the CPU reference path and/or the Vulkan device, for a set
// of models (GVB, or AIW with --anatomy) and resolutions. Each case runs once to warm up and then
// --runs times; it reports medians and spread, device timestamps next to wall time, voxel counts,
// the distance stage's passes, updates per second and modelled traffic against a buffer copy
// measured in the same run, peak host and device memory, Vulkan/CPU ratios and log-log slopes.
// Markdown on stdout (and --markdown FILE), JSON with --json FILE; progress on stderr.
//
// usage: aiw_bench [--runs N] [--resolutions 64,128,256,384] [--device cpu|gpu|both] [--threads T]
//                  [--json FILE] [--markdown FILE] [-q] [--anatomy MANIFEST] MODEL [[--anatomy MANIFEST] MODEL]...
//        aiw_bench --render RUN.json [--markdown FILE]      (the markdown of a saved run, re-rendered)
//        aiw_bench --compare BEFORE.json AFTER.json [--json FILE] [--markdown FILE]   (two saved runs)
// --anatomy applies to the MODEL that follows it. A Vulkan case whose grid does not fit the device
// is listed as skipped (so 768 and 1024 run where the device has the memory). Exit codes as aiw's:
// 2 bad usage, 3 bad input, 6 no Vulkan device (with --device gpu|both); no output file is written
// unless every case ran.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bench_analysis.hpp"
#include "bench_bandwidth.hpp"
#include "bench_case.hpp"
#include "bench_markdown.hpp"
#include "bench_stats.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/grid.hpp"
#include "io/anatomy_manifest.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/candidates_choice.hpp"
#include "vk/vk_context.hpp"

using namespace aiw;

namespace {

const char* kUsage =
    "usage: aiw_bench [--runs N] [--resolutions 64,128,256,384] [--device cpu|gpu|both] [--threads T]\n"
    "                 [--candidates K|auto] [--include-joints GLOBS] [--exclude-joints GLOBS]\n"
    "                 [--json FILE] [--markdown FILE] [-q] [--anatomy MANIFEST] MODEL [[--anatomy MANIFEST] MODEL]...\n"
    "       aiw_bench --render RUN.json [--markdown FILE]   (re-render the markdown of a saved --json run)\n"
    "       aiw_bench --compare BEFORE.json AFTER.json [--json FILE] [--markdown FILE]   (two saved runs, per stage)\n"
    "Times every stage of a bind on the CPU and/or the Vulkan device; --anatomy applies to the next MODEL.\n";

struct Model {
  std::string path, anatomy;
};

struct Args {
  int runs = 3, threads = 0, candidates = 0;
  JointRules joints;
  std::vector<int> resolutions = {64, 128, 256, 384};
  std::string device = "both", json, markdown, render;
  std::vector<std::string> compare;  // two saved runs
  bool quiet = false;
  std::vector<Model> models;
  std::string command;
};

int parse_int(const std::string& option, const std::string& text, int lo, int hi) {
  size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || v < lo || v > hi)
    fail(ErrorKind::Usage, option + " takes a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                               ", not '" + text + "'");
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  a.command = "aiw_bench";
  for (int i = 1; i < argc; ++i) a.command += std::string(" ") + argv[i];
  std::string pending_anatomy;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(ErrorKind::Usage, s + " needs a value\n" + kUsage);
      return argv[++i];
    };
    if (s == "--runs")
      a.runs = parse_int(s, value(), 1, 1000);
    else if (s == "--threads")
      a.threads = parse_int(s, value(), 0, 4096);
    else if (s == "--candidates")
      a.candidates = std::string(argv[i + 1]) == "auto" ? (++i, kCandidatesAuto) : parse_int(s, value(), 0, 64);
    else if (s == "--include-joints" || s == "--exclude-joints") {
      std::vector<std::string>& globs = s == "--include-joints" ? a.joints.include : a.joints.exclude;
      const std::string list = value();
      for (size_t start = 0; start <= list.size();) {
        const size_t comma = std::min(list.find(',', start), list.size());
        if (comma > start) globs.push_back(list.substr(start, comma - start));
        start = comma + 1;
      }
    } else if (s == "--resolutions") {
      a.resolutions.clear();
      const std::string list = value();
      size_t start = 0;
      while (start <= list.size()) {
        const size_t comma = list.find(',', start);
        a.resolutions.push_back(parse_int("--resolutions", list.substr(start, comma - start), 8, kMaxResolution));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    } else if (s == "--device") {
      a.device = value();
      if (a.device != "cpu" && a.device != "gpu" && a.device != "both")
        fail(ErrorKind::Usage, "--device is cpu, gpu or both, not '" + a.device + "'");
    } else if (s == "--json")
      a.json = value();
    else if (s == "--markdown")
      a.markdown = value();
    else if (s == "--render")
      a.render = value();
    else if (s == "--compare") {
      a.compare.push_back(value());
      a.compare.push_back(value());
    } else if (s == "--anatomy")
      pending_anatomy = value();
    else if (s == "-q" || s == "--quiet")
      a.quiet = true;
    else if (s == "-h" || s == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (!s.empty() && s[0] == '-')
      fail(ErrorKind::Usage, "unknown option '" + s + "'\n" + kUsage);
    else {
      a.models.push_back({s, pending_anatomy});
      pending_anatomy.clear();
    }
  }
  if (!pending_anatomy.empty())
    fail(ErrorKind::Usage, "--anatomy " + pending_anatomy + " must come before the model it belongs to");
  if (!a.render.empty() && !a.models.empty())
    fail(ErrorKind::Usage, "--render re-renders a saved run; it takes no models");
  if (!a.compare.empty() && (!a.models.empty() || !a.render.empty()))
    fail(ErrorKind::Usage, "--compare compares two saved runs; it takes no models and no --render");
  if (a.models.empty() && a.render.empty() && a.compare.empty())
    fail(ErrorKind::Usage, std::string("name at least one model (.glb or .gltf)\n") + kUsage);
  for (const std::string* out : {&a.json, &a.markdown}) {  // fail now, not after the whole benchmark
    if (out->empty()) continue;
    const std::filesystem::path dir = std::filesystem::absolute(*out).parent_path();
    if (!std::filesystem::is_directory(dir))
      fail(ErrorKind::Output, "cannot write " + *out + ": the folder " + dir.string() + " does not exist");
  }
  return a;
}

// What markdown_report reads of a saved run must be there (it indexes without checking).
void check_saved_run(const nlohmann::json& doc, const std::string& path) {
  auto need = [&](const nlohmann::json& o, std::initializer_list<const char*> keys, const std::string& where) {
    for (const char* k : keys)
      if (!o.is_object() || !o.contains(k))
        fail(ErrorKind::Input, path + ": " + where + " has no \"" + k + "\"; is it a run saved by aiw_bench --json?");
  };
  need(doc, {"meta", "rows", "slopes"}, "the document");
  need(doc["meta"], {"date", "command", "host", "threads", "runs", "host_copy_gbps"}, "meta");
  if (doc["meta"].contains("device"))
    need(doc["meta"]["device"], {"name", "type", "driver", "copy_gbps", "copy_bytes"}, "meta.device");
  for (const auto& r : doc["rows"]) {
    need(r, {"model", "mode", "resolution", "path"}, "a row");
    if (r.contains("skipped")) continue;
    need(r, {"grids", "voxels", "bones", "stages", "bind_total", "distance", "memory"}, "a row");
    need(r["bind_total"], {"median_s", "spread"}, "a row's bind_total");
    need(r["memory"], {"peak_host_bytes"}, "a row's memory");
    need(r["distance"], {"updates_per_s"}, "a row's distance");
    need(r["distance"],
         r["path"] == "gpu" ? std::initializer_list<const char*>{"passes", "brick_visits", "voxel_updates",
                                                                 "model_bytes_per_pass", "achieved_gbps"}
                            : std::initializer_list<const char*>{"voxels_settled"},
         "a row's distance");
    for (const auto& [k, v] : r["stages"].items()) need(v, {"median_s"}, "stage " + k);
  }
  for (const auto& s : doc["slopes"]) need(s, {"model", "mode", "path", "from", "to", "traversable_voxels"}, "a slope");
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(ErrorKind::Input, "cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return b;
}

int run(int argc, char** argv) {
  const Args args = parse(argc, argv);
  auto load_saved = [](const std::string& path) {
    try {
      nlohmann::json saved = nlohmann::json::parse(read_text(path));
      check_saved_run(saved, path);
      return saved;
    } catch (const nlohmann::json::exception& e) {
      fail(ErrorKind::Input, path + " is not a run saved by aiw_bench --json (" + e.what() + ")");
    }
  };
  if (!args.render.empty()) {
    const std::string md = bench::markdown_report(load_saved(args.render));
    if (!args.markdown.empty()) write_file_atomically(args.markdown, md);
    std::fputs(md.c_str(), stdout);
    return 0;
  }
  if (!args.compare.empty()) {
    const nlohmann::json c = bench::compare_runs(load_saved(args.compare[0]), load_saved(args.compare[1]));
    const std::string md = bench::markdown_comparison(c);
    if (!args.json.empty()) write_file_atomically(args.json, c.dump(2) + "\n");
    if (!args.markdown.empty()) write_file_atomically(args.markdown, md);
    std::fputs(md.c_str(), stdout);
    return 0;
  }
  auto say = [&](const std::string& line) {
    if (!args.quiet) std::fprintf(stderr, "aiw_bench: %s\n", line.c_str());
  };

  // Inputs first, so that a bad file fails before anything is timed.
  std::vector<GltfDocument> docs;
  std::vector<std::unique_ptr<Anatomy>> anatomies;
  for (const Model& m : args.models) {
    docs.push_back(load_gltf(m.path));
    anatomies.push_back(m.anatomy.empty() ? nullptr : std::make_unique<Anatomy>(load_anatomy(m.anatomy, docs.back())));
  }

  nlohmann::json meta = {
      {"date", utc_now()},
      {"command", args.command},
      {"host", bench::host_cpu_summary()},
      {"threads", args.threads > 0 ? args.threads : int(std::max(1u, std::thread::hardware_concurrency()))},
      {"runs", args.runs},
      {"candidates", args.candidates},
      {"aiw", "0.1.0"}};
  std::unique_ptr<VulkanContext> ctx;
  if (args.device != "cpu") {
    ctx = std::make_unique<VulkanContext>();
    say("Vulkan device " + ctx->info().name + "; measuring its buffer copy bandwidth");
    const bench::Bandwidth bw = bench::device_copy_bandwidth(*ctx);
    meta["device"] = {{"name", ctx->info().name},     {"type", ctx->info().type},
                      {"driver", ctx->info().driver}, {"timestamps", ctx->info().timestamp_period_ns > 0},
                      {"copy_gbps", bw.gbps},         {"copy_bytes", bw.bytes}};
  }
  say("measuring host memcpy bandwidth");
  meta["host_copy_gbps"] = bench::host_copy_bandwidth().gbps;

  nlohmann::json rows = nlohmann::json::array();
  for (size_t m = 0; m < docs.size(); ++m)
    for (int res : args.resolutions)
      for (const char* path : {"cpu", "gpu"}) {
        if (args.device != "both" && args.device != path) continue;
        bench::CaseSpec spec;
        spec.name = std::filesystem::path(args.models[m].path).stem().string();
        spec.doc = &docs[m];
        spec.anatomy = anatomies[m].get();
        spec.resolution = res;
        spec.gpu = std::string(path) == "gpu" ? ctx.get() : nullptr;
        spec.runs = args.runs;
        spec.threads = args.threads;
        spec.candidates = args.candidates;
        spec.joints = args.joints;
        rows.push_back(bench::run_case(spec, say));
        if (rows.back().contains("skipped")) say("skipped: " + rows.back()["skipped"].get<std::string>());
      }
  bench::add_ratios(rows);
  const nlohmann::json doc = {{"meta", meta}, {"rows", rows}, {"slopes", bench::slopes(rows)}};
  const std::string md = bench::markdown_report(doc);
  if (!args.json.empty()) write_file_atomically(args.json, doc.dump(2) + "\n");
  if (!args.markdown.empty()) write_file_atomically(args.markdown, md);
  std::fputs(md.c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const Error& e) {
    std::fprintf(stderr, "aiw_bench: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aiw_bench: internal error: %s\n", e.what());
    return 70;
  }
}
