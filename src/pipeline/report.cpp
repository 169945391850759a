// The bind report (report.hpp; schema in docs/report.md).
#include "pipeline/report.hpp"

namespace aiw {
namespace {

nlohmann::json grid_json(const GridSpec& grid, int resolution) {
  return {{"dims", {grid.dims.x, grid.dims.y, grid.dims.z}},
          {"voxel_width", grid.width},
          {"origin", {grid.origin.x, grid.origin.y, grid.origin.z}},
          {"resolution", resolution}};
}

nlohmann::json joints_json(const SkinBones& bones) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t j = 0; j < bones.joints.size(); ++j) {
    const JointReport& jr = bones.joints[j];
    nlohmann::json jj = {{"joint", j}, {"name", jr.name}, {"role", jr.role}};
    if (jr.rule) jj["rule"] = *jr.rule;
    if (jr.distance_to_skin) jj["distance_to_skin_voxels"] = *jr.distance_to_skin;
    if (!jr.anatomy_bone.empty()) jj["anatomy_bone"] = jr.anatomy_bone;
    if (jr.sources) jj["sources"] = *jr.sources;
    out.push_back(jj);
  }
  return out;
}

nlohmann::json bones_json(const SkinBind& s) {
  nlohmann::json out = nlohmann::json::array();
  const std::vector<int64_t>& reached = s.distances.solved.reached;
  for (size_t b = 0; b < s.bones.bones.size(); ++b) {
    const SolveBone& bone = s.bones.bones[b];
    out.push_back({{"joint", bone.joint},
                   {"name", s.bones.joints[size_t(bone.joint)].name},
                   {"sources", bone.sources.size()},
                   {"reached_voxels", reached[b] >= 0 ? nlohmann::json(reached[b]) : nlohmann::json()},
                   {"weighted_vertices", s.weights.per_bone_vertices[b]},
                   {"end_blends_vertices", s.weights.end_blended.empty() ? 0 : s.weights.end_blended[b]},
                   {"mode", bone.anatomic ? "AIW" : "GVB"}});
  }
  return out;
}

}  // namespace

nlohmann::json skin_report(const SkinBind& s) {
  const size_t* counts = s.voxels.counts;
  nlohmann::json rep;
  rep["skin"] = s.skins[0];
  rep["skins"] = s.skins;
  rep["name"] = s.name;
  rep["primitives"] = s.welded.prims.size();
  rep["vertices"] = s.welded.input_vertices;
  rep["welded_vertices"] = s.welded.mesh.positions.size();
  rep["triangles"] = s.welded.mesh.triangles.size();
  rep["grid"] = grid_json(s.welded.grid, s.resolution);
  rep["voxels"] = {{"total", s.welded.grid.count()},
                   {"exterior", counts[0]},
                   {"interior", counts[1]},
                   {"boundary", counts[2]},
                   {"traversable", s.graph.graph.size()}};
  if (s.anatomy) {
    nlohmann::json mus = nlohmann::json::array();
    for (const MuscleVoxels& m : s.anatomy_voxels.muscles) mus.push_back({{"name", m.name}, {"voxels", m.voxels}});
    rep["muscles"] = mus;
  }
  rep["muscle_classes"] = s.graph.classes.masks.size();
  if (!s.bones.repaired.empty()) rep["repaired_inverse_bind_matrices"] = s.bones.repaired;
  rep["bone_axis"] = {{"axis", s.bones.axis.name()},
                      {"joints_with_one_child", s.bones.axis.joints},
                      {"agreeing", s.bones.axis.agreeing}};
  rep["median_bone_length_voxels"] = s.bones.median_bone_length;
  rep["components"] = s.samples.components;
  rep["vertices_sampled_elsewhere"] = s.samples.moved;
  rep["distance"] = s.distances.solved.stats;
  if (s.on_device) {
    nlohmann::json dm = {{"voxelize skin", s.voxels.device_ms}, {"weights", s.weights.device_ms}};
    if (s.anatomy) dm["voxelize anatomy"] = s.anatomy_voxels.device_ms;
    dm["anatomic distance"] = s.distances.device_ms;
    rep["device_ms"] = dm;
  }
  rep["joints"] = joints_json(s.bones);
  rep["bones"] = bones_json(s);
  rep["warnings"] = s.warnings;
  return rep;
}

nlohmann::json bind_report(const std::vector<nlohmann::json>& skins, bool anatomy, const BindOptions& opt) {
  nlohmann::json report;
  report["skins"] = skins;
  report["mode"] = anatomy ? "AIW" : "GVB";
  report["options"] = {
      {"resolution", opt.resolution},
      {"neighbors", opt.neighbors},
      {"weights", weight_method_name(opt.weights.method)},
      {"facing", opt.weights.facing},
      {"visibility", opt.weights.visibility},
      {"chain_handover", opt.weights.chain_handover},
      {"alpha", opt.weights.alpha},
      {"max_influences", opt.weights.max_influences},
      {"prune", opt.weights.prune},
      {"candidates", opt.candidates == kCandidatesAuto ? nlohmann::json("auto") : nlohmann::json(opt.candidates)},
      {"device", opt.gpu ? "gpu" : "cpu"},
      {"verify", opt.verify}};
  return report;
}

}  // namespace aiw
