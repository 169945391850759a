// The markdown record of an aiw_bench run (stdout, and --markdown FILE): where it ran, then one table
// per question: stage times, Vulkan/CPU ratios, the distance stage's work and bandwidth, device
// timestamps against wall time, peak memory, and log-log slopes. Built from the JSON document that
// --json writes ({"meta", "rows", "slopes"}), so the two never disagree.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace aiw::bench {

std::string markdown_report(const nlohmann::json& doc);

// The markdown of compare_runs (bench_analysis.hpp): both runs' machines, then per case and stage
// "before → after (speedup)".
std::string markdown_comparison(const nlohmann::json& comparison);

}  // namespace aiw::bench
