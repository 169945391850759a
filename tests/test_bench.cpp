// aiw_bench end to end ([bench]): tiny resolutions, one run, so that the whole JSON/markdown contract
// is checked in seconds: every stage on both paths (the Vulkan one on lavapipe), LBS, ratios, slopes,
// device timestamps, peak memory, the bandwidth yardstick, an anatomy model, a case too large for
// the device listed as skipped, and clear errors (with no output file) for bad usage.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "test_gpu_context.hpp"
#include "test_util.hpp"

#ifdef AIW_BENCH_EXE

using namespace aiw::test;

namespace {
CommandResult run_bench(const std::string& args) { return run_command(std::string(AIW_BENCH_EXE) + " -q " + args); }
const nlohmann::json* find_row(const nlohmann::json& rows, const std::string& path, int res) {
  for (const auto& r : rows)
    if (r["path"] == path && r["resolution"] == res) return &r;
  return nullptr;
}
}  // namespace

TEST_CASE("aiw_bench times every stage on both paths and writes matching JSON and markdown", "[bench][gpu]") {
  const bool gpu = gpu_test_context() != nullptr;  // also selects lavapipe for the child process
  TempDir dir("aiw-bench");
  const std::string model = data_path("rigged/khronos-RiggedSimple/RiggedSimple.glb").string();
  const CommandResult r = run_bench(std::string("--runs 2 --resolutions 24,32 --device ") + (gpu ? "both" : "cpu") +
                                    " --json " + shell_quote((dir / "b.json").string()) + " --markdown " +
                                    shell_quote((dir / "b.md").string()) + " " + shell_quote(model));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json doc = nlohmann::json::parse(read_file(dir / "b.json"));
  const std::string md = read_file(dir / "b.md");
  CHECK(r.output.find(md) != std::string::npos);  // stdout carries the same markdown
  // a saved run re-renders to the same markdown
  const CommandResult again = run_bench("--render " + shell_quote((dir / "b.json").string()) + " --markdown " +
                                        shell_quote((dir / "again.md").string()));
  INFO(again.output);
  CHECK(again.exit_code == 0);
  CHECK(read_file(dir / "again.md") == md);
  // a run compared with itself: every case in both, every speedup exactly 1
  const CommandResult cmp =
      run_bench("--compare " + shell_quote((dir / "b.json").string()) + " " + shell_quote((dir / "b.json").string()) +
                " --json " + shell_quote((dir / "cmp.json").string()));
  INFO(cmp.output);
  REQUIRE(cmp.exit_code == 0);
  CHECK(cmp.output.find("two runs compared") != std::string::npos);
  const nlohmann::json c = nlohmann::json::parse(read_file(dir / "cmp.json"));
  CHECK(c["cases"].size() == doc["rows"].size());
  CHECK(c["only_before"].empty());
  CHECK(c["only_after"].empty());
  for (const auto& k : c["cases"]) {
    CHECK(k["stages"].contains("anatomic distance"));
    for (const auto& [stage, v] : k["stages"].items()) CHECK(v["speedup"].get<double>() == 1.0);
  }
  for (const char* section : {"## Stage times", "## The anatomic distance stage", "## Peak memory", "## Scaling"})
    CHECK(md.find(section) != std::string::npos);

  const auto& rows = doc["rows"];
  REQUIRE(rows.size() == (gpu ? 4u : 2u));
  for (const auto& row : rows) {
    INFO(row.dump());
    CHECK(row["mode"] == "GVB");
    CHECK(row["voxels"]["traversable"].get<long>() > 0);
    CHECK(row["voxels"]["total"].get<long>() >= row["voxels"]["traversable"].get<long>());
    for (const char* s : {"voxelize skin", "build voxel graph", "anatomic distance", "weights", "LBS"}) {
      REQUIRE(row["stages"].contains(s));
      CHECK(row["stages"][s]["min_s"].get<double>() <= row["stages"][s]["median_s"].get<double>());
      CHECK(row["stages"][s]["median_s"].get<double>() <= row["stages"][s]["max_s"].get<double>());
    }
    CHECK_FALSE(row["stages"].contains("voxelize anatomy"));
    CHECK(row["bind_total"]["median_s"].get<double>() > 0);
    CHECK(row["memory"]["peak_host_bytes"].get<double>() > 1e6);
    CHECK(row["distance"]["updates_per_s"].get<double>() > 0);
  }
  // The CPU settles every traversable voxel once per bone on this connected mesh.
  const nlohmann::json* cpu = find_row(rows, "cpu", 32);
  REQUIRE(cpu);
  CHECK((*cpu)["distance"]["voxels_settled"].get<long>() ==
        (*cpu)["voxels"]["traversable"].get<long>() * (*cpu)["bones"].get<long>());
  REQUIRE(doc["slopes"].size() == (gpu ? 2u : 1u));
  CHECK(doc["slopes"][0]["stages"].contains("anatomic distance"));
  CHECK(doc["slopes"][0]["traversable_voxels"].get<double>() > 1.5);
  CHECK(doc["meta"]["host_copy_gbps"].get<double>() > 0);
  if (!gpu) return;

  const nlohmann::json* g = find_row(rows, "gpu", 32);
  REQUIRE(g);
  INFO(g->dump());
  CHECK(doc["meta"]["device"]["copy_gbps"].get<double>() > 0);
  CHECK((*g)["memory"]["peak_device_bytes"].get<double>() > 0);
  CHECK((*g)["distance"]["passes"].get<long>() > 0);
  CHECK((*g)["distance"]["brick_visits"].get<long>() >= (*g)["distance"]["passes"].get<long>());
  // Every reached voxel was lowered from "far" at least once (sources are seeded, not lowered).
  CHECK((*g)["distance"]["voxel_updates"].get<long>() > (*cpu)["distance"]["voxels_settled"].get<long>() / 2);
  CHECK((*g)["distance"]["achieved_gbps"].get<double>() > 0);
  // The default weights (heat, no anatomy) run on the CPU on both paths: no device time for that stage.
  CHECK((*g)["stages"]["weights"]["device_ms"].get<double>() == 0);
  for (const char* s : {"voxelize skin", "anatomic distance", "LBS"}) {
    CHECK((*g)["stages"][s]["device_ms"].get<double>() > 0);
    CHECK((*g)["stages"][s]["device_ms"].get<double>() <= 1e3 * (*g)["stages"][s]["max_s"].get<double>() + 1e-6);
  }
  for (const char* s : {"voxelize skin", "anatomic distance", "weights", "LBS", "bind total"})
    CHECK((*g)["speedup_vs_cpu"][s].get<double>() > 0);
  CHECK(md.find("## Vulkan device vs CPU") != std::string::npos);
  CHECK(md.find("device time by timestamps") != std::string::npos);
}

TEST_CASE("aiw_bench binds an anatomy model with AIW and times its anatomy voxelization", "[bench]") {
  TempDir dir("aiw-bench");
  const std::string ex = std::string(AIW_SOURCE_DIR) + "/examples/shoulder/";
  const CommandResult r =
      run_bench("--runs 1 --resolutions 24 --device cpu --json " + shell_quote((dir / "b.json").string()) +
                " --anatomy " + shell_quote(ex + "shoulder.anatomy.json") + " " + shell_quote(ex + "shoulder.glb"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json doc = nlohmann::json::parse(read_file(dir / "b.json"));
  REQUIRE(doc["rows"].size() == 1);
  CHECK(doc["rows"][0]["mode"] == "AIW");
  CHECK(doc["rows"][0]["stages"]["voxelize anatomy"]["median_s"].get<double>() > 0);
  CHECK(doc["slopes"].empty());  // one resolution: nothing to fit
}

TEST_CASE("aiw_bench lists a Vulkan case that does not fit the device as skipped", "[bench][gpu]") {
  if (!gpu_test_context()) return;
  const std::string model = data_path("rigged/khronos-CesiumMan/CesiumMan.glb").string();
  const CommandResult r = run_bench("--runs 1 --resolutions 2048 --device gpu " + shell_quote(model));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("## Skipped cases") != std::string::npos);
  CHECK(r.output.find("The largest resolution that fits is") != std::string::npos);
}

TEST_CASE("aiw_bench rejects bad usage and bad input with a clear error and writes nothing", "[bench]") {
  TempDir dir("aiw-bench");
  const std::string json = shell_quote((dir / "b.json").string());
  const std::string model = shell_quote(data_path("rigged/khronos-RiggedSimple/RiggedSimple.glb").string());
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  const Case cases[] = {
      {"--json " + json + " --frobnicate " + model, 2, "unknown option '--frobnicate'"},
      {"--json " + json + " --resolutions 64,4 " + model, 2, "--resolutions takes a whole number from 8"},
      {"--json " + json + " --runs two " + model, 2, "--runs takes a whole number"},
      {"--json " + json + " --device tpu " + model, 2, "--device is cpu, gpu or both"},
      {"--json " + json + " " + model + " --anatomy x.json", 2, "must come before the model"},
      {"--json " + json, 2, "name at least one model"},
      {"--json " + json + " --device cpu " + shell_quote((dir / "missing.glb").string()), 3, "missing.glb"},
      {"--render " + model, 3, "is not a run saved by aiw_bench --json"},
      {"--render " + shell_quote(data_path("rigged/khronos-Fox/metadata.json").string()), 3, "has no \"meta\""},
      {"--render x.json " + model, 2, "takes no models"},
      {"--compare " + json, 2, "--compare needs a value"},
      {"--compare x.json y.json " + model, 2, "compares two saved runs"},
      {"--compare " + model + " " + model, 3, "is not a run saved by aiw_bench --json"},
      {"--json " + shell_quote((dir / "no/such/dir/b.json").string()) + " --device cpu " + model, 5, "does not exist"},
  };
  for (const Case& c : cases) {
    const CommandResult r = run_bench(c.args);
    INFO(c.args << "\n" << r.output);
    CHECK(r.exit_code == c.code);
    CHECK(r.output.find(c.says) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "b.json"));
  }
}

#endif  // AIW_BENCH_EXE
