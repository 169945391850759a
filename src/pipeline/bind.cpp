// Orchestrates one bind: per group of skins over one skeleton (skin_groups.hpp), the stages of bind_stages.hpp
// in order on one Backend, then the report (report.hpp).
#include "pipeline/bind.hpp"

#include <algorithm>
#include <thread>

#include "core/error.hpp"
#include "pipeline/backend.hpp"
#include "pipeline/bind_stages.hpp"
#include "pipeline/path_choice.hpp"
#include "pipeline/report.hpp"
#include "pipeline/skin_groups.hpp"

namespace aiw {
namespace {

// The K whose labels the distance stage may keep (the pre-flight counts them): what --candidates chooses for
// the group's joints, of which the weighted bones are a subset.
int labels_k(const SkinGroup& group, const BindOptions& opt) {
  return choose_candidates(opt.candidates, group.skeleton.joints.size(), opt.weights.max_influences, group.joint_sets,
                           opt.weights.method == WeightMethod::Heat)
      .k;
}

// Which crossover of --device auto on lavapipe applies (path_choice.hpp): anatomy's; the K nearest one when the
// distances of some group of skins will be solved for the K nearest bones only (labels_k, as the bind decides it);
// else every bone's field.
LavapipeCrossover lavapipe_crossover(const GltfDocument& doc, const Anatomy* anatomy, const BindOptions& opt) {
  if (anatomy) return kLavapipeAnatomy;
  for (const SkinGroup& group : group_skins(doc))
    if (labels_k(group, opt) > 0) return kLavapipeNearest;
  return kLavapipeEveryBone;
}

std::string grid_size(const GridSpec& g) {
  return std::to_string(g.dims.x) + "x" + std::to_string(g.dims.y) + "x" + std::to_string(g.dims.z);
}

// The voxel stages: weld and grid, the skin, the traversal graph, the anatomy (AIW) and its muscle classes.
void bind_voxels(const GltfDocument& doc, const SkinGroup& group, const Anatomy* anatomy, const BindOptions& opt,
                 Backend& backend, Progress& progress, const std::string& label, SkinBind& s) {
  progress.stage(label + ": weld vertices");
  s.welded = weld_skin(doc, group, opt.resolution, backend, label, labels_k(group, opt));
  progress.end();

  progress.stage(label + ": voxelize skin at " + grid_size(s.welded.grid));
  s.voxels = voxelize_skin_stage(s.welded, backend, progress);
  progress.end();

  progress.stage(label + ": build voxel graph");
  s.graph = build_voxel_graph(s.voxels.bricks);
  s.voxels.bricks = VoxelBricks();  // the graph holds the traversable voxels from here on
  progress.end();
  if (s.graph.graph.size() == 0) fail(ErrorKind::Bind, doc.path + " " + label + ": the skin has no voxels");

  if (anatomy) {
    progress.stage(label + ": voxelize anatomy");
    s.anatomy_voxels = voxelize_anatomy(*anatomy, group, s.welded.grid, s.graph.graph, backend, progress);
    progress.end();
  }
  assign_anatomy_classes(s.graph, s.anatomy_voxels);  // without muscles: the one class 0
}

// The weight stages: bones and their sources, where each vertex samples, Eq. 1, Eq. 2.
void bind_weights(const GltfDocument& doc, const SkinGroup& group, const Anatomy* anatomy, const BindOptions& opt,
                  Backend& backend, Progress& progress, const std::string& label, SkinBind& s) {
  progress.stage(label + ": bones from the skeleton");
  s.bones = skin_bones(group, s.welded, s.graph, anatomy, s.anatomy_voxels, opt.joints, label);
  progress.end();
  s.warnings = s.bones.warnings;
  if (s.bones.bones.empty())
    fail(ErrorKind::Bind, doc.path + " " + label +
                              ": no joint can carry weight (every joint is an end marker, an IK target, excluded, or "
                              "outside the skin); check --include-joints/--exclude-joints");

  progress.stage(label + ": sample voxels of the vertices");
  s.samples = sample_vertices(s.graph, s.welded, s.bones, opt.neighbors);
  progress.end();
  if (s.samples.moved > 0)
    s.warnings.push_back(label + ": " + std::to_string(s.samples.moved) +
                         " vertices lie in no voxel reached by a bone (separate islands or loose vertices); they "
                         "take the distances of the nearest reached voxel");

  progress.stage(label + ": anatomic distance for " + std::to_string(s.bones.bones.size()) + " bones (" +
                 std::to_string(s.graph.graph.size()) + " voxels, " + std::to_string(opt.neighbors) + " neighbours)");
  s.distances = solve_skin_distances(group, s.welded, s.graph, s.bones, s.samples, anatomy, opt.neighbors,
                                     opt.candidates, opt.weights, backend, progress);
  progress.end();

  progress.stage(label + ": weights");
  s.weights =
      skin_weights(group, s.welded, s.graph, s.samples, s.distances, s.bones, opt.weights, opt.joints.rules, backend);
  progress.end();
  if (!s.weights.fallback.empty()) s.warnings.push_back(label + ": " + s.weights.fallback);
}

// One group of skins over one skeleton: its stages, its influences into `influences`, its part of the report.
nlohmann::json bind_skin(const GltfDocument& doc, const SkinGroup& group, const Anatomy* anatomy,
                         const BindOptions& opt, Backend& backend, Progress& progress,
                         std::vector<PrimitiveInfluences>& influences, std::vector<std::string>& warnings) {
  const std::string label = group.label(doc);
  SkinBind s;
  s.skins = group.skins;
  s.name = group.skeleton.name;
  s.resolution = opt.resolution;
  s.anatomy = anatomy != nullptr;
  s.on_device = backend.on_device();
  bind_voxels(doc, group, anatomy, opt, backend, progress, label, s);
  bind_weights(doc, group, anatomy, opt, backend, progress, label, s);
  scatter_influences(doc, group, s.welded, s.bones, s.weights, opt.weights.max_influences, influences);
  warnings.insert(warnings.end(), s.warnings.begin(), s.warnings.end());
  return skin_report(s);
}

}  // namespace

BindResult bind(const GltfDocument& doc, const Anatomy* anatomy, const BindOptions& options, Progress& progress) {
  BindOptions opt = options;
  opt.weights.method = resolve_weight_method(options.weights.method, anatomy != nullptr);
  if (opt.weights.method != WeightMethod::Heat) opt.joints.rules.axis_children = false;  // a heat-weights rule
  if (opt.neighbors != 6 && opt.neighbors != 26) fail(ErrorKind::Usage, "--neighbors must be 6 or 26");
  check_weight_options(opt.weights, 1);
  if (opt.candidates < kCandidatesAuto || (opt.candidates > 0 && opt.candidates < opt.weights.max_influences))
    fail(ErrorKind::Usage, "--candidates " + std::to_string(opt.candidates) +
                               " must be auto, 0 (every bone) or at least --max-influences (" +
                               std::to_string(opt.weights.max_influences) + ")");
  const int threads = opt.threads > 0 ? opt.threads : std::max(1, int(std::thread::hardware_concurrency()));
  const PathChoice path = choose_path(doc, opt.resolution, opt.gpu, !opt.auto_path || opt.verify, {},
                                      lavapipe_crossover(doc, anatomy, opt));
  progress.note("path: " + path.reason);
  const std::unique_ptr<Backend> backend = make_backend(path.gpu ? opt.gpu : nullptr, opt.verify, threads);
  BindResult result;
  result.on_device = path.gpu;
  result.influences.resize(doc.primitives.size());
  std::vector<nlohmann::json> skins;
  for (const SkinGroup& group : group_skins(doc))
    skins.push_back(bind_skin(doc, group, anatomy, opt, *backend, progress, result.influences, result.warnings));
  result.report = bind_report(skins, anatomy != nullptr, opt);
  result.report["path"] = {{"path", path.gpu ? "gpu" : "cpu"}, {"reason", path.reason}};
  result.report["options"]["device"] = path.gpu ? "gpu" : "cpu";
  return result;
}

void check_bind_fits_device(const GltfDocument& doc, const BindOptions& opt) {
  if (!opt.gpu) return;
  const std::unique_ptr<Backend> backend = make_backend(opt.gpu, false, 1);
  for (const SkinGroup& group : group_skins(doc))
    weld_skin(doc, group, opt.resolution, *backend, group.label(doc), labels_k(group, opt));  // throws: no fit
}

}  // namespace aiw
