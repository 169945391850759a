// What aiw_bench derives from its rows (bench_case.hpp): the Vulkan/CPU ratio of each heavy stage
// for cases measured on both paths, and the log-log slope of each stage's time against resolution.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aiw::bench {

// The stages that get ratios and slopes, and "bind total".
const std::vector<std::string>& compared_stages();

// Adds "speedup_vs_cpu": {stage: CPU median / device median} to every Vulkan row that has a CPU row
// of the same model, mode and resolution (a value > 1: the device is faster). Ratios are only formed
// between rows of the same run, so on the same machine.
void add_ratios(nlohmann::json& rows);

// Per (model, mode, path) with >= 2 resolutions: {"model", "mode", "path", "from", "to",
// "traversable_voxels": slope, "stages": {stage: slope}}. A stage whose cost follows the voxel count
// has the voxels' slope (~3); voxels x path length would be ~4.
nlohmann::json slopes(const nlohmann::json& rows);

// Two saved runs side by side, for every case (model, mode, resolution, path) that both ran:
// {"before": meta, "after": meta, "cases": [{model, mode, resolution, path, "stages": {stage:
// {"before_s", "after_s", "speedup"}}}], "only_before": [...], "only_after": [...]} (case labels).
// speedup = before / after: above 1 the second run is faster.
nlohmann::json compare_runs(const nlohmann::json& before, const nlohmann::json& after);

// The median seconds of `stage` in a row ("bind total" included); -1 when the row lacks it.
double stage_median(const nlohmann::json& row, const std::string& stage);

}  // namespace aiw::bench
