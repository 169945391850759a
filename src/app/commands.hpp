// The subcommands of the aiw command line: their options (filled by CLI11) and what running them does.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "anatomy/arm_raise.hpp"
#include "pipeline/bind.hpp"
#include "rig/humanoid.hpp"

namespace aiw {

struct BindCommand {
  std::string input, output, anatomy, report, preview;
  RigOptions rig;       // --anatomy auto: joint names (--rig) and --map
  std::string fit_dir;  // --anatomy auto: keep the fitted anatomy here (default: a temporary folder)
  BindOptions options;
  std::vector<std::string> include_joints, exclude_joints;
  std::vector<std::string> disable_rules;  // rig rules to turn off (rig/rig_rules.hpp)
  std::string device = "auto";             // auto | gpu | cpu
  bool verify = false;
  bool quiet = false;
};
void add_bind_command(CLI::App& app, BindCommand& cmd);
int run_bind(const BindCommand& cmd);

struct CompareCommand {
  std::string a, b, json;
  std::string side_by_side;  // --side-by-side OUT.png: both weight sets' dominant bones on one pose
  int poses = 20;
  double max_angle = 35.0;
  unsigned seed = 1;
};
void add_compare_command(CLI::App& app, CompareCommand& cmd);
int run_compare(const CompareCommand& cmd);

struct WrapCommand {
  std::vector<std::string> inputs;  // anatomy manifests (.json) and OBJ files
  std::string output, report, units;
  double offset_mm = 4.0, close_mm = 6.0, smooth_mm = 0.0;
  int resolution = 384, triangles = 20000, taubin = 10, threads = 0;
  bool no_fill = false, quiet = false;
};
void add_wrap_command(CLI::App& app, WrapCommand& cmd);
int run_wrap(const WrapCommand& cmd);

struct PreviewCommand {
  std::string input, output, view = "front", animation, pose, color, bone, size = "240x320", title;
  std::string anatomy;  // --anatomy: draw this anatomy inside the skin instead (app/preview_anatomy.cpp)
  double time = -1.0;   // < 0: not given
  int frames = 0;       // 0: not given
  int supersample = 2;
};
void add_preview_command(CLI::App& app, PreviewCommand& cmd);
int run_preview(const PreviewCommand& cmd);
int run_preview_anatomy(const PreviewCommand& cmd);

struct AnatomyCommand {
  std::string input, output, template_dir;
  RigOptions rig;
  ArmRaiseOptions raise;
  std::vector<std::string> binds, labels;  // measure
  std::string anatomy_manifest, json;      // measure
  int resolution = 256;
  bool sheet = false, quiet = false;
  CLI::App* fit = nullptr;  // the subcommands, to tell which one ran
  CLI::App* match = nullptr;
  CLI::App* raise_arm = nullptr;
  CLI::App* measure = nullptr;
};
void add_anatomy_command(CLI::App& app, AnatomyCommand& cmd);
int run_anatomy(const AnatomyCommand& cmd);

// `aiw serve` and `aiw worker` (the same options where they overlap; docs/service.md).
struct ServeCommand {
  std::string listen = "127.0.0.1:8080", store = "aiw-store", device = "auto", token_file, redis, web_root, port_file;
  std::string worker_name;
  int jobs = -1;  // -1: not given (embedded 1; --redis 0)
  int max_upload_mib = 256, max_resolution = 1024, max_queue = 64, threads = 0, max_result_mib = 512;
  double job_timeout = 600, result_ttl = 86400, visibility_timeout = 60, upload_timeout = 600;
  bool quiet = false;
  bool worker_mode = false;  // `aiw worker`
};
void add_serve_command(CLI::App& app, ServeCommand& cmd);
void add_worker_command(CLI::App& app, ServeCommand& cmd);
int run_serve(ServeCommand cmd);
int run_worker(ServeCommand cmd);

// `aiw submit IN -o OUT --server URL [bind options]`: the service's client.
struct SubmitCommand {
  std::string input, output, server, anatomy, report, preview, token_file, idempotency_key;
  // Bind options as given (empty: not given, the server's default, which is `aiw bind`'s)
  std::string resolution, alpha, max_influences, prune, neighbors;
  std::vector<std::string> include_joints, exclude_joints;
  std::string rig, map_file;  // with --anatomy auto: the fit's joint names and joint map
  bool verify = false, quiet = false;
  double timeout = 0;  // seconds to wait for the job (0: no limit)
};
void add_submit_command(CLI::App& app, SubmitCommand& cmd);
int run_submit(const SubmitCommand& cmd);

}  // namespace aiw
