// `aiw anatomy`: the full-body anatomy template fitted into a character (docs/anatomy-fit.md).
//   aiw anatomy fit IN.glb -o DIR [--map joints.json] [--rig auto|...] [--resolution 256] [--sheet]
//   aiw anatomy match IN.glb [--map joints.json] [--rig auto|...]      which joint is which, and the front
//   aiw anatomy raise-arm IN.glb -o pose.json [--side right|left|both]  the shoulder example's arm raise
//   aiw anatomy measure GVB.glb AIW.glb --anatomy DIR/anatomy.json       its measures (docs/shoulder.md)
#include <cstdio>
#include <filesystem>

#include "anatomy/arm_raise_measures.hpp"
#include "anatomy/fit.hpp"
#include "anatomy/fit_character.hpp"
#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "render/anatomy_sheet.hpp"
#include "rig/humanoid.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

static std::string rig_help() {
  std::string s = "joint names: auto (the preset that matches most joints, else the hierarchy), hierarchy, or one of";
  for (const auto& n : rig_preset_names()) s += " " + n;
  return s;
}

void add_anatomy_command(CLI::App& app, AnatomyCommand& cmd) {
  CLI::App* a = app.add_subcommand("anatomy", "fit the full-body anatomy template into a humanoid character");
  a->require_subcommand(1);
  CLI::App* f =
      a->add_subcommand("fit", "write an anatomy manifest with its meshes for a character (what --anatomy reads)");
  f->add_option("input", cmd.input, "the rigged character (.glb or .gltf)")->required()->check(CLI::ExistingFile);
  f->add_option("-o,--output", cmd.output, "folder to write anatomy.json, bones/, muscles/ and fit_report.json into")
      ->required();
  f->add_option("--rig", cmd.rig.rig, rig_help())->default_val("auto");
  f->add_option("--map", cmd.rig.map_file, "JSON joint map {\"aiw_joint_map\": 1, \"joints\": {role: joint}}")
      ->check(CLI::ExistingFile);
  f->add_option("--resolution", cmd.resolution, "voxel grid of the fit: use the resolution you will bind at")
      ->default_val(256)
      ->check(CLI::Range(16, 2048));
  f->add_option("--template", cmd.template_dir, "the anatomy template folder (default: the one shipped with aiw)")
      ->check(CLI::ExistingDirectory);
  f->add_flag("--sheet", cmd.sheet,
              "also render DIR/fit_sheet.png: the fitted bones and muscles in the translucent skin");
  f->add_flag("-q,--quiet", cmd.quiet, "print nothing but errors");
  cmd.fit = f;
  CLI::App* m = a->add_subcommand("match", "say which joint of the character is which, and where its front is");
  m->add_option("input", cmd.input, "the rigged character (.glb or .gltf)")->required()->check(CLI::ExistingFile);
  m->add_option("--rig", cmd.rig.rig, rig_help())->default_val("auto");
  m->add_option("--map", cmd.rig.map_file, "JSON joint map {\"aiw_joint_map\": 1, \"joints\": {role: joint}}")
      ->check(CLI::ExistingFile);
  cmd.match = m;
  CLI::App* r = a->add_subcommand("raise-arm",
                                  "write a pose file that raises the arm(s) to 150 degrees, as the shoulder example");
  r->add_option("input", cmd.input, "the rigged character (.glb or .gltf)")->required()->check(CLI::ExistingFile);
  r->add_option("-o,--output", cmd.output, "the pose file to write (.json; for aiw preview --pose)")->required();
  r->add_option("--side", cmd.raise.side, "right, left or both")
      ->default_val("right")
      ->check(CLI::IsMember({"right", "left", "both"}));
  r->add_option("--elevation", cmd.raise.elevation_deg, "final elevation of the upper arm, degrees (0: hanging)")
      ->default_val(150)
      ->check(CLI::Range(0.0, 180.0));
  r->add_option("--rig", cmd.rig.rig, rig_help())->default_val("auto");
  r->add_option("--map", cmd.rig.map_file, "JSON joint map")->check(CLI::ExistingFile);
  cmd.raise_arm = r;
  CLI::App* ms =
      a->add_subcommand("measure", "the shoulder example's measures with the arm raised, for binds of one character");
  ms->add_option("binds", cmd.binds, "bound characters (.glb/.gltf) of one skeleton, e.g. a GVB and an AIW bind")
      ->required()
      ->check(CLI::ExistingFile);
  ms->add_option("--anatomy", cmd.anatomy_manifest,
                 "the fitted anatomy (anatomy.json of aiw anatomy fit): its thorax bones pick the chest skin")
      ->required()
      ->check(CLI::ExistingFile);
  ms->add_option("--labels", cmd.labels, "one label per bind, comma-separated")->delimiter(',');
  ms->add_option("--side", cmd.raise.side, "right, left or both")
      ->default_val("right")
      ->check(CLI::IsMember({"right", "left", "both"}));
  ms->add_option("--json", cmd.json, "also write the figures as JSON");
  ms->add_option("--rig", cmd.rig.rig, rig_help())->default_val("auto");
  ms->add_option("--map", cmd.rig.map_file, "JSON joint map")->check(CLI::ExistingFile);
  cmd.measure = ms;
}

// The humanoid reading of a document's main skeleton.
static Humanoid humanoid_of(const GltfDocument& doc, const RigOptions& rig, Character& c) {
  c = character_of(doc);
  return analyse_humanoid(doc.skins[size_t(c.skin)], c.pose.position, c.mesh.positions, rig);
}

static int run_raise_arm(const AnatomyCommand& cmd) {
  const GltfDocument doc = load_gltf(cmd.input);
  Character c;
  const Humanoid h = humanoid_of(doc, cmd.rig, c);
  const ArmRaise r = plan_arm_raise(doc, h, c.skin, c.pose.position, cmd.raise);
  write_file_atomically(cmd.output, r.pose_file().dump(2) + "\n");
  for (const auto& j : r.joints) std::printf("%-24s %+7.1f degrees\n", j.name.c_str(), j.degrees);
  std::printf("rest elevation of the upper arm: right %.1f, left %.1f degrees; wrote %s\n", r.rest_elevation_deg[0],
              r.rest_elevation_deg[1], cmd.output.c_str());
  return 0;
}

static int run_measure(const AnatomyCommand& cmd) {
  nlohmann::json all = nlohmann::json::array();
  std::printf("%-14s %12s %10s %14s\n", "bind", "chest drag", "volume", "shoulder top");
  for (size_t i = 0; i < cmd.binds.size(); ++i) {
    const GltfDocument doc = load_gltf(cmd.binds[i]);
    Character c;
    const Humanoid h = humanoid_of(doc, cmd.rig, c);
    const Anatomy anatomy = load_anatomy(cmd.anatomy_manifest, doc);
    const ArmRaise r = plan_arm_raise(doc, h, c.skin, c.pose.position, cmd.raise);
    const ArmRaiseMeasures m = measure_arm_raise(doc, anatomy, h, r, c.skin);
    const std::string label =
        i < cmd.labels.size() ? cmd.labels[i] : std::filesystem::path(cmd.binds[i]).stem().string();
    std::printf("%-14s %11.2f%% %10.3f %13.2f%%\n", label.c_str(), 100 * m.thorax_drag_rms / m.height, m.volume_ratio,
                100 * m.cap_distance_change / m.height);
    nlohmann::json j = m.to_json();
    j["label"] = label;
    all.push_back(j);
  }
  std::printf(
      "(chest drag: RMS displacement of the chest skin; shoulder top: mean change of its distance to the GH "
      "joint; both in %% of the character's height)\n");
  if (!cmd.json.empty()) write_file_atomically(cmd.json, all.dump(2) + "\n");
  return 0;
}

static int run_match(const AnatomyCommand& cmd) {
  const GltfDocument doc = load_gltf(cmd.input);
  const Character c = character_of(doc);
  const Skin& skin = doc.skins[size_t(c.skin)];
  const Humanoid h = analyse_humanoid(skin, c.pose.position, c.mesh.positions, cmd.rig);
  std::printf("%s: skin %d (%zu joints), %s; front from %s\n", cmd.input.c_str(), c.skin, skin.joints.size(),
              h.method.c_str(), h.facing.c_str());
  std::printf("up (%.3f, %.3f, %.3f)  anterior (%.3f, %.3f, %.3f)  right (%.3f, %.3f, %.3f)\n", h.up.x, h.up.y, h.up.z,
              h.anterior.x, h.anterior.y, h.anterior.z, h.right.x, h.right.y, h.right.z);
  for (const auto& role : rig_roles()) {
    const auto it = h.roles.find(role);
    if (it == h.roles.end()) continue;
    std::printf("  %-12s", role.c_str());
    for (int j : it->second) std::printf(" %s", skin.joints[size_t(j)].name.c_str());
    std::printf("\n");
  }
  std::printf("  extras:     ");
  for (int j : h.extras) std::printf(" %s", skin.joints[size_t(j)].name.c_str());
  std::printf("\n");
  for (const auto& n : h.notes) std::printf("note: %s\n", n.c_str());
  return 0;
}

static int run_fit(const AnatomyCommand& cmd) {
  Progress progress(!cmd.quiet);
  progress.stage("read " + cmd.input);
  const GltfDocument doc = load_gltf(cmd.input);
  progress.end();
  FitOptions opt;
  opt.resolution = cmd.resolution;
  opt.rig = cmd.rig;
  opt.template_dir = cmd.template_dir;
  FitResult fit = fit_anatomy(doc, opt, progress);
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& [name, s] : progress.timings()) stages.push_back({{"stage", name}, {"seconds", s}});
  fit.report["stages"] = stages;
  write_fit(fit, cmd.output);
  if (cmd.sheet) {
    progress.stage("render the fit sheet");
    VulkanContext ctx;
    AnatomyPicture pic;
    pic.title = std::filesystem::path(cmd.input).filename().string() + " - fitted anatomy";
    pic.skin = fit.skin_mesh, pic.up = fit.up, pic.anterior = fit.anterior;
    for (const auto& m : fit.meshes) (m.bone ? pic.bones : pic.muscles).push_back(m.mesh);
    write_anatomy_sheet(ctx, pic, (std::filesystem::path(cmd.output) / "fit_sheet.png").string());
    progress.end();
  }
  for (const auto& w : fit.warnings) progress.note("warning: " + w);
  progress.note("anatomy fit: " + fit.summary);
  progress.note("wrote " + (std::filesystem::path(cmd.output) / "anatomy.json").string() +
                " (report: fit_report.json)");
  return 0;
}

int run_anatomy(const AnatomyCommand& cmd) {
  if (cmd.match && cmd.match->parsed()) return run_match(cmd);
  if (cmd.fit && cmd.fit->parsed()) return run_fit(cmd);
  if (cmd.raise_arm && cmd.raise_arm->parsed()) return run_raise_arm(cmd);
  if (cmd.measure && cmd.measure->parsed()) return run_measure(cmd);
  return 0;
}

}  // namespace aiw
