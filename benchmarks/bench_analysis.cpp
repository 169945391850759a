#include "bench_analysis.hpp"

#include <cmath>
#include <map>
#include <tuple>

#include "bench_stats.hpp"

namespace aiw::bench {

const std::vector<std::string>& compared_stages() {
  static const std::vector<std::string> s = {"voxelize skin", "voxelize anatomy", "anatomic distance", "weights",
                                             "LBS",           "bind total"};
  return s;
}

double stage_median(const nlohmann::json& row, const std::string& stage) {
  if (row.contains("skipped")) return -1;
  if (stage == "bind total") return row["bind_total"]["median_s"].get<double>();
  if (!row.contains("stages") || !row["stages"].contains(stage)) return -1;
  return row["stages"][stage]["median_s"].get<double>();
}

namespace {
using Key = std::tuple<std::string, std::string, int>;
Key key_of(const nlohmann::json& r) {
  return {r["model"].get<std::string>(), r["mode"].get<std::string>(), r["resolution"].get<int>()};
}
}  // namespace

void add_ratios(nlohmann::json& rows) {
  std::map<Key, const nlohmann::json*> cpu;
  for (const auto& r : rows)
    if (r["path"] == "cpu" && !r.contains("skipped")) cpu[key_of(r)] = &r;
  for (auto& r : rows) {
    if (r["path"] != "gpu" || r.contains("skipped")) continue;
    const auto c = cpu.find(key_of(r));
    if (c == cpu.end()) continue;
    nlohmann::json ratio = nlohmann::json::object();
    for (const auto& s : compared_stages()) {
      const double a = stage_median(*c->second, s), b = stage_median(r, s);
      if (a > 0 && b > 0) ratio[s] = a / b;
    }
    r["speedup_vs_cpu"] = ratio;
  }
}

nlohmann::json slopes(const nlohmann::json& rows) {
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<const nlohmann::json*>> series;
  for (const auto& r : rows)
    if (!r.contains("skipped"))
      series[{r["model"].get<std::string>(), r["mode"].get<std::string>(), r["path"].get<std::string>()}].push_back(&r);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [key, list] : series) {
    if (list.size() < 2) continue;
    std::vector<double> res, vox;
    for (const auto* r : list) {
      res.push_back((*r)["resolution"].get<double>());
      vox.push_back((*r)["voxels"]["traversable"].get<double>());
    }
    nlohmann::json s = {{"model", std::get<0>(key)}, {"mode", std::get<1>(key)},
                        {"path", std::get<2>(key)},  {"from", res.front()},
                        {"to", res.back()},          {"traversable_voxels", log_log_slope(res, vox)}};
    for (const auto& st : compared_stages()) {
      std::vector<double> x, t;
      for (const auto* r : list) {
        const double m = stage_median(*r, st);
        if (m >= 0) x.push_back((*r)["resolution"].get<double>()), t.push_back(m);
      }
      const double slope = log_log_slope(x, t);
      if (!std::isnan(slope)) s["stages"][st] = slope;
    }
    out.push_back(s);
  }
  return out;
}

nlohmann::json compare_runs(const nlohmann::json& before, const nlohmann::json& after) {
  auto key = [](const nlohmann::json& r) {
    return std::make_tuple(r["model"].get<std::string>(), r["mode"].get<std::string>(), r["resolution"].get<int>(),
                           r["path"].get<std::string>());
  };
  auto label = [](const nlohmann::json& r) {
    return r["model"].get<std::string>() + " " + r["mode"].get<std::string>() + " " +
           std::to_string(r["resolution"].get<int>()) + " " + r["path"].get<std::string>();
  };
  std::map<std::tuple<std::string, std::string, int, std::string>, const nlohmann::json*> a, b;
  for (const auto& r : before["rows"])
    if (!r.contains("skipped")) a[key(r)] = &r;
  for (const auto& r : after["rows"])
    if (!r.contains("skipped")) b[key(r)] = &r;
  nlohmann::json out = {{"before", before["meta"]},
                        {"after", after["meta"]},
                        {"cases", nlohmann::json::array()},
                        {"only_before", nlohmann::json::array()},
                        {"only_after", nlohmann::json::array()}};
  for (const auto& [k, ra] : a) {
    const auto it = b.find(k);
    if (it == b.end()) {
      out["only_before"].push_back(label(*ra));
      continue;
    }
    nlohmann::json c = {{"model", std::get<0>(k)},
                        {"mode", std::get<1>(k)},
                        {"resolution", std::get<2>(k)},
                        {"path", std::get<3>(k)},
                        {"stages", nlohmann::json::object()}};
    for (const auto& st : compared_stages()) {
      const double x = stage_median(*ra, st), y = stage_median(*it->second, st);
      if (x > 0 && y > 0) c["stages"][st] = {{"before_s", x}, {"after_s", y}, {"speedup", x / y}};
    }
    out["cases"].push_back(c);
  }
  for (const auto& [k, rb] : b)
    if (!a.count(k)) out["only_after"].push_back(label(*rb));
  return out;
}

}  // namespace aiw::bench
