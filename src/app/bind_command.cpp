// `aiw bind`: read a glTF (and an anatomy manifest), compute weights, write the glTF and a report.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "pipeline/bind_job.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

// The options of stage 3 (how distances become weights).
static void add_weight_options(CLI::App* b, WeightOptions& w) {
  b->add_option("--alpha", w.alpha, "bind smoothness alpha of Eq. 2, in [0, 1]")
      ->default_val(w.alpha)
      ->check(CLI::Range(0.0, 1.0));
  b->add_option("--max-influences", w.max_influences, "most joints per vertex (1-4 in JOINTS_0; 5-8 adds JOINTS_1)")
      ->default_val(w.max_influences)
      ->check(CLI::Range(1, 8));
  b->add_option_function<std::string>(
       "--weights", [&w](const std::string& v) { parse_weight_method(v, w.method); },
       "how distances become weights: heat (diffusion over the skin from each vertex's nearest bones, the shape of "
       "Blender's automatic weights), eq2 (the paper's Eq. 2 per vertex), or auto: heat without anatomy, eq2 with it")
      ->check(CLI::IsMember({"auto", "heat", "eq2"}))
      ->type_name("auto|heat|eq2")
      ->default_str("auto");
  b->add_option("--facing", w.facing,
                "with --weights heat: how much a vertex takes the bone it faces away from rather than the nearer one "
                "across a crease (an ankle, an armpit): its distance x 2 / (cos + 1 + F); larger is milder, 0 off")
      ->default_val(w.facing)
      ->check(CLI::Range(0.0, 100.0));
  b->add_option("--visibility", w.visibility,
                "with --weights heat: a vertex that cannot see its nearest bone through the skin (a lower jaw behind "
                "an open mouth, skin under an outfit) takes its weights from its neighbours, as in Blender: on|off")
      ->type_name("on|off")
      ->default_str("on");
  b->add_option(
       "--chain-handover", w.chain_handover,
       "with --weights heat: where a vertex's nearest bones lie in different chains (a lower leg and an IK "
       "foot, two fingers), choose between them by A x the straight-line + (1 - A) x the voxel distance; 0 off")
      ->default_val(w.chain_handover)
      ->check(CLI::Range(0.0, 1.0));
  b->add_option("--prune", w.prune, "with --weights eq2: drop weights below this share before keeping the largest")
      ->default_val(w.prune)
      ->check(CLI::Range(0.0, 0.99));
}

void add_bind_command(CLI::App& app, BindCommand& cmd) {
  CLI::App* b = app.add_subcommand("bind", "compute skinning weights for a rigged glTF (.glb/.gltf)");
  b->add_option("input", cmd.input, "the rigged character (.glb or .gltf)")->required()->check(CLI::ExistingFile);
  b->add_option("-o,--output", cmd.output, "where to write the bound character (.glb or .gltf)")->required();
  b->add_option("--anatomy", cmd.anatomy,
                "anatomy manifest (JSON): bone and muscle meshes and pass penalties (AIW); 'auto' fits the full-body "
                "template into a humanoid first (docs/anatomy-fit.md)")
      ->check(CLI::Validator([](std::string& v) { return v == "auto" ? std::string() : CLI::ExistingFile(v); },
                             "FILE|auto"));
  b->add_option(
       "--rig", cmd.rig.rig,
       "with --anatomy auto: joint names, auto|hierarchy|mixamo|unreal|unity|vrm|rigify|quaternius|anatomical|generic")
      ->default_val("auto");
  b->add_option("--map", cmd.rig.map_file, "with --anatomy auto: JSON joint map (docs/anatomy-fit.md)")
      ->check(CLI::ExistingFile);
  b->add_option("--fit-dir", cmd.fit_dir,
                "with --anatomy auto: also write the fitted anatomy (anatomy.json, meshes, report) here");
  b->add_option("--resolution", cmd.options.resolution, "voxels along the longest axis of the skin")
      ->default_val(256)
      ->check(CLI::Range(8, 2048));
  add_weight_options(b, cmd.options.weights);
  b->add_option("--candidates", cmd.options.candidates,
                "solve only the K nearest bones of each voxel (exact, both paths); 0: every bone; auto: with the "
                "heat weights 4 from 16 bones, with Eq. 2 8 from 56 bones, else every bone. At least --max-influences")
      ->transform(CLI::Transformer(std::map<std::string, std::string>{{"auto", std::to_string(kCandidatesAuto)}}))
      ->type_name("auto|K")
      ->default_str("auto")
      ->check(CLI::Range(kCandidatesAuto, 64));
  b->add_option("--neighbors", cmd.options.neighbors, "voxel neighbourhood of the distance: 26 or 6")
      ->default_val(26)
      ->check(CLI::IsMember({6, 26}));
  b->add_option("--include-joints", cmd.include_joints,
                "joints to weight even if the rules would not (comma-separated globs, * and ?)")
      ->delimiter(',');
  b->add_option("--exclude-joints", cmd.exclude_joints, "joints never to weight (comma-separated globs)")
      ->delimiter(',');
  b->add_option("--disable-rules", cmd.disable_rules,
                "rig rules to turn off (comma-separated): trust-bind-matrices, tip-nodes, far-joints, near-joints, "
                "bone-axis, axis-children, chain-boundaries, end-blends, or all (see the README, \"Which joints get "
                "weight\")")
      ->delimiter(',');
  b->add_option("--chain-sharpness", cmd.options.joints.rules.chain_power,
                "how sharply a vertex between bones far apart in the skeleton (a foot under an IK controller and "
                "the lower leg) goes to the stronger one: their shares are raised to this power (1: as Eq. 2 gives)")
      ->default_val(cmd.options.joints.rules.chain_power)
      ->check(CLI::Range(1.0, 64.0));
  b->add_option("--end-sharpness", cmd.options.joints.rules.end_power,
                "how sharply a wide chain end (a head, a hand) hands over to the bone it hangs from: the weights of "
                "the vertices it dominates are raised to this power (1: as Eq. 2 gives)")
      ->default_val(cmd.options.joints.rules.end_power)
      ->check(CLI::Range(1.0, 64.0));
  b->add_option("--device", cmd.device,
                "where the heavy stages run: auto (the faster path: a GPU when there is one; with only a CPU Vulkan "
                "device such as lavapipe, the CPU reference, but for every bone's field on a grid past the measured "
                "crossover), gpu, or cpu (the reference)")
      ->default_val("auto")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}));
  b->add_flag("--verify", cmd.verify,
              "run the Vulkan path and the CPU reference and fail, naming the first differing voxel, if they disagree");
  b->add_option("--threads", cmd.options.threads, "worker threads (0: all cores)")->default_val(0);
  b->add_option("--report", cmd.report, "write a JSON report: grid, voxel counts, bones, stage timings, warnings");
  b->add_option("--preview", cmd.preview,
                "after the bind, render a PNG sheet of the new weights (dominant joint per vertex, front, back and "
                "side, in the rest pose, and with an animation at its first and last keyframes)");
  b->add_flag("-q,--quiet", cmd.quiet, "print nothing but errors");
}

// Refuses, before any work, outputs that could not be written: a wrong extension or a missing folder.
static void check_output_path(const std::string& path, const std::vector<std::string>& extensions) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(path).extension().string();
  if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
    std::string list;
    for (const auto& e : extensions) list += (list.empty() ? "" : " or ") + e;
    fail(ErrorKind::Usage, "output " + path + " must end in " + list);
  }
  const fs::path folder = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    fail(ErrorKind::Output, "cannot write " + path + ": folder " + folder.string() + " does not exist");
}

// The Vulkan device of --device auto|gpu (nullptr for the CPU reference). auto falls back to the CPU
// with a note when there is no device; gpu (or --verify) makes that an error.
static std::unique_ptr<VulkanContext> open_device(const BindCommand& cmd, Progress& progress) {
  if (cmd.verify && cmd.device == "cpu")
    fail(ErrorKind::Usage, "--verify compares the Vulkan path with the CPU; it needs --device auto or gpu");
  std::string why;
  if (cmd.verify && !vulkan_available(&why)) fail(ErrorKind::Device, "--verify: no Vulkan device: " + why);
  std::string note;
  std::unique_ptr<VulkanContext> ctx = open_bind_device(cmd.device, note);
  if (!note.empty()) progress.note(note);
  return ctx;
}

int run_bind(const BindCommand& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  check_output_path(cmd.output, {".glb", ".gltf"});
  if (!cmd.report.empty()) check_output_path(cmd.report, {".json"});
  if (!cmd.preview.empty()) check_output_path(cmd.preview, {".png"});
  Progress progress(!cmd.quiet);
  BindJobInput in;
  in.label = in.path = cmd.input;
  in.anatomy.fit = cmd.anatomy == "auto";
  if (!in.anatomy.fit) in.anatomy.path = cmd.anatomy;
  in.anatomy.rig = cmd.rig;
  in.anatomy.fit_dir = cmd.fit_dir;
  BindJobOptions opt;
  opt.bind = cmd.options;
  opt.bind.joints.include = cmd.include_joints;
  opt.bind.joints.exclude = cmd.exclude_joints;
  disable_rig_rules(opt.bind.joints.rules, cmd.disable_rules);
  opt.verify = cmd.verify;
  opt.bind.auto_path = cmd.device == "auto";
  opt.preview = !cmd.preview.empty();
  opt.output_label = cmd.output;
  const bool glb = std::filesystem::path(cmd.output).extension() == ".glb";
  opt.encode_glb = glb;
  const std::unique_ptr<VulkanContext> gpu = open_device(cmd, progress);
  const BindJobResult job = run_bind_job(in, opt, gpu.get(), progress);
  if (job.error) {
    std::fprintf(stderr, "aiw: %s%s\n",
                 job.error->unexpected ? "internal error: " : "error: ", job.error->message.c_str());
    return job.error->exit_code();
  }
  if (glb)
    write_file_atomically(cmd.output, job.glb);
  else
    save_gltf(*job.doc, job.influences, cmd.output);
  if (!cmd.preview.empty()) write_file_atomically(cmd.preview, job.preview_png);
  for (const auto& w : job.warnings) progress.note("warning: " + w);

  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!cmd.report.empty()) {
    nlohmann::json rep = job.report;
    rep["total_seconds"] = total;
    rep["peak_memory_bytes"] = peak_resident_bytes();
    write_file_atomically(cmd.report, rep.dump(2) + "\n");
  }
  progress.note("wrote " + cmd.output + " in " + std::to_string(int(total * 1000 + 0.5)) + " ms" +
                (cmd.report.empty() ? "" : " (report: " + cmd.report + ")"));
  return 0;
}

}  // namespace aiw
