#include "bench_markdown.hpp"

#include <cstdio>
#include <sstream>
#include <vector>

#include "bench_analysis.hpp"

namespace aiw::bench {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
// Seconds with three decimals, "—" for a stage the row does not have.
std::string secs(const nlohmann::json& row, const std::string& stage) {
  const double m = stage_median(row, stage);
  return m < 0 ? "—" : fmt("%.3f", m);
}
std::string mib(double bytes) { return fmt("%.0f", bytes / (1024.0 * 1024.0)); }
std::string grid_text(const nlohmann::json& row) {
  std::string s;
  for (const auto& g : row["grids"]) {
    if (!s.empty()) s += " + ";
    s +=
        std::to_string(g[0].get<int>()) + "×" + std::to_string(g[1].get<int>()) + "×" + std::to_string(g[2].get<int>());
  }
  return s;
}
std::string big(double v) {  // 12.3 M, 4.5 k
  if (v >= 1e9) return fmt("%.2f G", v / 1e9);
  if (v >= 1e6) return fmt("%.1f M", v / 1e6);
  if (v >= 1e3) return fmt("%.1f k", v / 1e3);
  return fmt("%.0f", v);
}
std::string label(const nlohmann::json& r) {
  return "| " + r["model"].get<std::string>() + " | " + r["mode"].get<std::string>() + " | " +
         std::to_string(r["resolution"].get<int>()) + " |";
}
// A table header: the given leading columns, then one column per compared stage, and the rule.
std::string stage_table_header(const std::vector<std::string>& leading) {
  std::string head = "|", rule = "|";
  for (const auto& c : leading) head += " " + c + " |", rule += "---|";
  for (const auto& st : compared_stages()) head += " " + st + " |", rule += "---|";
  return head + "\n" + rule + "\n";
}

double other_stages(const nlohmann::json& r) {
  double s = 0;
  for (const char* k :
       {"weld vertices", "build voxel graph", "bones from the skeleton", "sample voxels of the vertices"}) {
    const double m = stage_median(r, k);
    if (m > 0) s += m;
  }
  return s;
}

}  // namespace

std::string markdown_report(const nlohmann::json& doc) {
  std::ostringstream o;
  const auto& meta = doc["meta"];
  const auto& rows = doc["rows"];
  o << "# aiw_bench, " << meta["date"].get<std::string>() << "\n\n";
  o << "- command: `" << meta["command"].get<std::string>() << "`\n";
  o << "- host: " << meta["host"].get<std::string>() << ", " << meta["threads"].get<int>()
    << " CPU threads for the CPU path; host memcpy " << fmt("%.1f", meta["host_copy_gbps"].get<double>())
    << " GB/s (read + write)\n";
  if (meta.contains("device")) {
    const auto& d = meta["device"];
    o << "- Vulkan device: " << d["name"].get<std::string>() << " (" << d["type"].get<std::string>() << "), driver "
      << d["driver"].get<std::string>() << "; buffer copy " << fmt("%.1f", d["copy_gbps"].get<double>())
      << " GB/s (read + write, " << mib(d["copy_bytes"].get<double>()) << " MiB, timestamps)\n";
  } else {
    o << "- Vulkan device: none used (--device cpu)\n";
  }
  o << "- " << meta["runs"].get<int>() << " timed runs per case after one warm-up; times are medians, spread is "
    << "(max − min) / median of the whole bind\n\n";

  o << "## Stage times (s)\n\n| model | mode | res | path | grid | voxels | traversable | bones | voxelize skin | "
       "voxelize anatomy | other stages | anatomic distance | weights | bind total | spread | LBS (ms) |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (r.contains("skipped")) continue;
    o << label(r) << " " << r["path"].get<std::string>() << " | " << grid_text(r) << " | "
      << big(r["voxels"]["total"].get<double>()) << " | " << big(r["voxels"]["traversable"].get<double>()) << " | "
      << r["bones"].get<long>() << " | " << secs(r, "voxelize skin") << " | " << secs(r, "voxelize anatomy") << " | "
      << fmt("%.3f", other_stages(r)) << " | " << secs(r, "anatomic distance") << " | " << secs(r, "weights") << " | "
      << secs(r, "bind total") << " | " << fmt("%.0f%%", 100 * r["bind_total"]["spread"].get<double>()) << " | "
      << fmt("%.3f", 1e3 * stage_median(r, "LBS")) << " |\n";
  }

  bool any_ratio = false;
  for (const auto& r : rows) any_ratio = any_ratio || r.contains("speedup_vs_cpu");
  if (any_ratio) {
    o << "\n## Vulkan device vs CPU (CPU time ÷ device time; above 1 the device is faster)\n\n"
      << stage_table_header({"model", "mode", "res"});
    for (const auto& r : rows) {
      if (!r.contains("speedup_vs_cpu")) continue;
      o << label(r);
      for (const auto& s : compared_stages()) {
        const auto& q = r["speedup_vs_cpu"];
        o << " " << (q.contains(s) ? fmt("%.2f", q[s].get<double>()) : "—") << " |";
      }
      o << "\n";
    }
  }

  o << "\n## The anatomic distance stage\n\nCPU: voxels settled by Dijkstra (one per reached voxel and bone). "
       "Vulkan: relaxation passes, (brick, bone) visits, voxels lowered, and the modelled traffic of the kernels "
       "(bench_case.hpp) against the measured buffer copy.\n\n"
       "| model | mode | res | path | passes | brick visits | voxel updates | updates/s | time (s) | device time (ms) "
       "| "
       "traffic/pass (MB) | achieved GB/s | of copy bandwidth "
       "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const double copy = meta.contains("device") ? meta["device"]["copy_gbps"].get<double>() : 0.0;
  for (const auto& r : rows) {
    if (r.contains("skipped")) continue;
    const auto& d = r["distance"];
    o << label(r) << " " << r["path"].get<std::string>() << " | ";
    if (r["path"] == "gpu") {
      const double gbps = d["achieved_gbps"].get<double>();
      o << d["passes"].get<uint64_t>() << " | " << big(d["brick_visits"].get<double>()) << " | "
        << big(d["voxel_updates"].get<double>()) << " | " << big(d["updates_per_s"].get<double>()) << " | "
        << secs(r, "anatomic distance") << " | "
        << fmt("%.1f", r["stages"]["anatomic distance"].value("device_ms", 0.0)) << " | "
        << fmt("%.2f", d["model_bytes_per_pass"].get<double>() / 1e6) << " | " << fmt("%.2f", gbps) << " | "
        << (copy > 0 ? fmt("%.0f%%", 100 * gbps / copy) : "—") << " |\n";
    } else {
      o << "— | — | " << big(d["voxels_settled"].get<double>()) << " | " << big(d["updates_per_s"].get<double>())
        << " | " << secs(r, "anatomic distance") << " | — | — | — | — |\n";
    }
  }

  bool any_gpu = false;
  for (const auto& r : rows) any_gpu = any_gpu || (r["path"] == "gpu" && !r.contains("skipped"));
  if (any_gpu) {
    o << "\n## Vulkan stages: device time by timestamps / wall time (ms)\n\nWall time includes uploads, "
         "read-backs and host-side preparation.\n\n| model | mode | res | voxelize skin | voxelize anatomy | "
         "anatomic distance | weights | LBS |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows) {
      if (r["path"] != "gpu" || r.contains("skipped")) continue;
      o << label(r);
      for (const char* s : {"voxelize skin", "voxelize anatomy", "anatomic distance", "weights", "LBS"}) {
        if (!r["stages"].contains(s)) {
          o << " — |";
          continue;
        }
        const auto& st = r["stages"][s];
        const int digits = std::string(s) == "LBS" || std::string(s) == "weights" ? 2 : 1;
        const char* f = digits == 2 ? "%.2f" : "%.1f";
        o << " " << fmt(f, st.value("device_ms", 0.0)) << " / " << fmt(f, 1e3 * st["median_s"].get<double>()) << " |";
      }
      o << "\n";
    }
  }

  o << "\n## Peak memory (MiB; host: resident set of the benchmark process during the case)\n\n"
       "| model | mode | res | path | host | device |\n|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (r.contains("skipped")) continue;
    const auto& m = r["memory"];
    o << label(r) << " " << r["path"].get<std::string>() << " | " << mib(m["peak_host_bytes"].get<double>()) << " | "
      << (m.contains("peak_device_bytes") ? mib(m["peak_device_bytes"].get<double>()) : "—") << " |\n";
  }

  if (doc.contains("slopes") && !doc["slopes"].empty()) {
    o << "\n## Scaling: log-log slope of time against resolution\n\nA stage whose cost follows the voxel count "
         "has the traversable voxels' slope (≈ 3); voxels × path length would be ≈ 4.\n\n"
      << stage_table_header({"model", "mode", "path", "resolutions", "traversable voxels"});
    for (const auto& s : doc["slopes"]) {
      o << "| " << s["model"].get<std::string>() << " | " << s["mode"].get<std::string>() << " | "
        << s["path"].get<std::string>() << " | " << fmt("%.0f", s["from"].get<double>()) << "–"
        << fmt("%.0f", s["to"].get<double>()) << " | " << fmt("%.2f", s["traversable_voxels"].get<double>()) << " |";
      for (const auto& st : compared_stages())
        o << " "
          << (s.contains("stages") && s["stages"].contains(st) ? fmt("%.2f", s["stages"][st].get<double>()) : "—")
          << " |";
      o << "\n";
    }
  }

  bool any_skipped = false;
  for (const auto& r : rows) any_skipped = any_skipped || r.contains("skipped");
  if (any_skipped) {
    o << "\n## Skipped cases\n\n";
    for (const auto& r : rows)
      if (r.contains("skipped"))
        o << "- " << r["model"].get<std::string>() << " " << r["mode"].get<std::string>() << " at "
          << r["resolution"].get<int>() << " on " << r["path"].get<std::string>() << ": "
          << r["skipped"].get<std::string>() << "\n";
  }
  return o.str();
}

std::string markdown_comparison(const nlohmann::json& c) {
  std::ostringstream o;
  o << "# aiw_bench: two runs compared (speedup = before ÷ after; above 1 the second run is faster)\n\n";
  for (const char* side : {"before", "after"}) {
    const auto& m = c[side];
    o << "- " << side << ": " << m["date"].get<std::string>() << ", " << m["host"].get<std::string>() << ", "
      << (m.contains("device")
              ? m["device"]["name"].get<std::string>() + " (" + m["device"]["driver"].get<std::string>() + ")"
              : std::string("no Vulkan device"))
      << "; `" << m["command"].get<std::string>() << "`\n";
  }
  o << "\n" << stage_table_header({"model", "mode", "res", "path"});
  for (const auto& k : c["cases"]) {
    o << "| " << k["model"].get<std::string>() << " | " << k["mode"].get<std::string>() << " | "
      << k["resolution"].get<int>() << " | " << k["path"].get<std::string>() << " |";
    for (const auto& s : compared_stages()) {
      if (!k["stages"].contains(s)) {
        o << " — |";
        continue;
      }
      const auto& v = k["stages"][s];
      o << " " << fmt("%.3f", v["before_s"].get<double>()) << " → " << fmt("%.3f", v["after_s"].get<double>()) << " ("
        << fmt("%.2f", v["speedup"].get<double>()) << ") |";
    }
    o << "\n";
  }
  for (const char* side : {"only_before", "only_after"})
    if (!c[side].empty()) {
      o << "\nOnly in the " << (std::string(side) == "only_before" ? "first" : "second") << " run:";
      for (const auto& l : c[side]) o << " " << l.get<std::string>() << ";";
      o << "\n";
    }
  return o.str();
}

}  // namespace aiw::bench
