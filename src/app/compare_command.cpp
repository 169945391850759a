// `aiw compare A B`: how far two weight sets on the same mesh are apart (see pipeline/compare.hpp).
#include <cstdio>
#include <filesystem>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "pipeline/compare.hpp"
#include "render/preview.hpp"
#include "rig/posing.hpp"

namespace aiw {

void add_compare_command(CLI::App& app, CompareCommand& cmd) {
  CLI::App* c = app.add_subcommand("compare", "score two weight sets on the same mesh (e.g. artist's against aiw's)");
  c->add_option("a", cmd.a, "the reference (.glb/.gltf), e.g. the artist-weighted original")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("b", cmd.b, "the file to score, same mesh")->required()->check(CLI::ExistingFile);
  c->add_option("--poses", cmd.poses, "random poses")->default_val(20)->check(CLI::Range(1, 10000));
  c->add_option("--max-angle", cmd.max_angle, "largest joint rotation of a random pose, degrees")
      ->default_val(35.0)
      ->check(CLI::Range(0.0, 180.0));
  c->add_option("--seed", cmd.seed, "random seed of the poses")->default_val(1);
  c->add_option("--json", cmd.json, "also write the scores as JSON to this file");
  c->add_option("--side-by-side", cmd.side_by_side,
                "also draw both weight sets (dominant bone, front and side) on one pose of a's skeleton to this PNG");
}

int run_compare(const CompareCommand& cmd) {
  const GltfDocument a = load_gltf(cmd.a);
  const GltfDocument b = load_gltf(cmd.b);
  CompareOptions o;
  o.poses = cmd.poses;
  o.max_angle_degrees = cmd.max_angle;
  o.seed = cmd.seed;
  const CompareResult r = compare_weights(a, b, o);
  std::printf("vertices            %zu\n", r.vertices);
  if (r.skipped_reference_vertices > 0)
    std::printf("skipped             %zu vertices whose weights in %s are unusable (NaN, negative or all zero)\n",
                r.skipped_reference_vertices, cmd.a.c_str());
  std::printf("deformation RMS     %.5f of the bounding-box diagonal (mean of %d poses)\n", r.deformation_rms, o.poses);
  std::printf("deformation p99     %.5f\n", r.deformation_p99);
  std::printf("weight difference   %.4f (1/2 sum |wa - wb| a vertex)\n", r.weight_difference);
  std::printf("dominant joint      %.1f%% of vertices agree\n", 100.0 * r.dominant_agreement);
  std::printf("error by joint      ");
  for (size_t i = 0; i < r.by_reference_joint.size() && i < 5; ++i)
    std::printf("%s%s %.0f%%", i ? ", " : "", r.by_reference_joint[i].name.c_str(),
                100.0 * r.by_reference_joint[i].error_share);
  std::printf(" (share of the squared error, by the reference's dominant joint)\n");
  if (!cmd.json.empty()) {
    nlohmann::json j = r.to_json();
    j["a"] = cmd.a;
    j["b"] = cmd.b;
    j["poses"] = o.poses;
    j["max_angle_degrees"] = o.max_angle_degrees;
    j["seed"] = o.seed;
    write_file_atomically(cmd.json, j.dump(2) + "\n");
  }
  if (!cmd.side_by_side.empty()) {
    // The same pose for both: a's first animation half-way through, else a's rest pose.
    PreviewOptions p;
    p.views = {View::Front, View::Side};
    p.color = PreviewColor::Dominant;
    if (!a.model.animations.empty()) {
      const auto [t0, t1] = animation_range(a, 0);
      p.animation = "0";
      p.time = 0.5 * (t0 + t1);
    }
    const std::string na = std::filesystem::path(cmd.a).filename().string();
    const std::string nb = std::filesystem::path(cmd.b).filename().string();
    p.title = "dominant bone: A " + na + " | B " + nb;
    render_sheet(a, {original_weight_set(a, "A"), original_weight_set(b, "B")}, p, cmd.side_by_side);
    std::printf("side by side        %s\n", cmd.side_by_side.c_str());
  }
  return 0;
}

}  // namespace aiw
