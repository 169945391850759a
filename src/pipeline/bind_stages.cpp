// The stages of one skin's bind (bind_stages.hpp).
#include "pipeline/bind_stages.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <thread>
#include <unordered_map>

#include "core/error.hpp"
#include "cpu/facing.hpp"
#include "cpu/heat_weights.hpp"
#include "cpu/segment_occlusion.hpp"
#include "pipeline/bone_visibility.hpp"
#include "pipeline/candidate_tail.hpp"
#include "pipeline/candidates_choice.hpp"
#include "pipeline/chain_handover.hpp"
#include "pipeline/chain_weights.hpp"
#include "pipeline/end_blends.hpp"
#include "pipeline/heat_candidates.hpp"
#include "pipeline/sampling.hpp"
#include "pipeline/sources.hpp"
#include "rig/bind_pose.hpp"

namespace aiw {
namespace {

struct Vec3Key {
  uint32_t x, y, z;
  bool operator==(const Vec3Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct Vec3KeyHash {
  size_t operator()(const Vec3Key& k) const {
    return (size_t(k.x) * 73856093u) ^ (size_t(k.y) * 19349663u) ^ (size_t(k.z) * 83492791u);
  }
};

Vec3Key key_of(const glm::vec3& p) {
  auto bits = [](float f) {
    if (f == 0.0f) f = 0.0f;  // -0 == +0
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
  };
  return {bits(p.x), bits(p.y), bits(p.z)};
}

bool inside_grid(const GridSpec& g, const TriMesh& m) {
  const glm::dvec3 lo = m.bbox_min(), hi = m.bbox_max();
  const glm::dvec3 top = g.origin + glm::dvec3(g.dims) * g.width;
  return glm::all(glm::greaterThanEqual(lo, g.origin)) && glm::all(glm::lessThanEqual(hi, top));
}

// The muscles' bit masks: bit m of a traversable voxel set where muscle m contains it.
void voxelize_muscles(const Anatomy& anatomy, const GridSpec& grid, const TraversalGraph& graph, Backend& backend,
                      Progress& progress, AnatomyVoxels& out) {
  if (!out.bones.empty() && !anatomy.muscles.empty()) out.muscle_masks.assign(graph.size(), 0);
  for (size_t m = 0; m < anatomy.muscles.size() && !out.bones.empty(); ++m) {
    const AnatomyMuscle& mu = anatomy.muscles[m];
    if (!inside_grid(grid, mu.mesh))
      fail(ErrorKind::Input, anatomy.path + ": muscle '" + mu.name + "' (" + mu.source +
                                 ") reaches outside the skin's bounding box; check the manifest's units and transform");
    const WindowOccupancy occ = backend.voxelize_occupancy(grid, mu.mesh, "muscle '" + mu.name + "'", out.device_ms);
    size_t n = 0;
    occ.for_each_occupied(grid, [&](int64_t i) {
      const int32_t v = graph.compact_of(i);
      if (v >= 0) out.muscle_masks[size_t(v)] |= uint64_t(1) << m, ++n;
    });
    out.muscles.push_back({mu.name, n});
    progress.update(double(m + 1) / double(anatomy.muscles.size() + out.bones.size()));
  }
}

// The anatomy bones' occupancies; each must lie mostly inside the skin.
void voxelize_anatomy_bones(const Anatomy& anatomy, const GridSpec& grid, const TraversalGraph& graph, Backend& backend,
                            AnatomyVoxels& out) {
  for (int b : out.bones) {
    const AnatomyBone& bo = anatomy.bones[b];
    if (!inside_grid(grid, bo.mesh))
      fail(ErrorKind::Input, anatomy.path + ": bone '" + bo.name + "' (" + bo.source +
                                 ") lies outside the skin's bounding box; check the manifest's units and transform");
    out.bone_occupancy.push_back(backend.voxelize_occupancy(grid, bo.mesh, "bone '" + bo.name + "'", out.device_ms));
    size_t total = 0, inside = 0;
    out.bone_occupancy.back().for_each_occupied(grid, [&](int64_t i) { ++total, inside += graph.compact_of(i) >= 0; });
    if (total == 0 || 2 * inside < total)
      fail(ErrorKind::Input, anatomy.path + ": bone '" + bo.name + "' (" + bo.source + ") lies outside the skin (" +
                                 std::to_string(inside) + " of its " + std::to_string(total) +
                                 " voxels are inside); check the manifest's units and transform");
  }
}

std::string no_voxel_warning(const std::string& label, const std::string& joint) {
  return label + ": joint '" + joint +
         "' has no traversable voxel on its bone, so it gets no weight (it lies outside the skinned mesh)";
}

std::vector<int> bone_joints(const SkinBones& bones) {
  std::vector<int> out;
  for (const auto& b : bones.bones) out.push_back(b.joint);
  return out;
}

}  // namespace

WeldedSkin weld_skin(const GltfDocument& doc, const SkinGroup& group, int resolution, const Backend& backend,
                     const std::string& label, int labels_k) {
  WeldedSkin w;
  std::vector<std::unordered_map<Vec3Key, uint32_t, Vec3KeyHash>> index(size_t(group.joint_sets));
  for (size_t i = 0; i < doc.primitives.size(); ++i) {
    const SkinnedPrimitive& p = doc.primitives[i];
    const int k = group.position_of(p.skin);
    if (k < 0) continue;
    const int set = group.joint_set[size_t(k)];
    w.prims.push_back(int(i));
    w.input_vertices += p.positions.size();
    std::vector<uint32_t> map(p.positions.size());
    for (size_t v = 0; v < p.positions.size(); ++v) {
      auto [it, fresh] = index[size_t(set)].try_emplace(key_of(p.positions[v]), uint32_t(w.mesh.positions.size()));
      if (fresh) w.mesh.positions.push_back(p.positions[v]), w.joint_set.push_back(set);
      map[v] = it->second;
    }
    for (const auto& t : p.triangles) w.mesh.triangles.push_back({map[t.x], map[t.y], map[t.z]});
    w.remap.push_back(std::move(map));
  }
  check_mesh(w.mesh, doc.path + " " + label);
  backend.check_fits(w.mesh, resolution, labels_k);
  w.grid = make_grid(w.mesh.bbox_min(), w.mesh.bbox_max(), resolution);
  return w;
}

SkinVoxels voxelize_skin_stage(const WeldedSkin& skin, Backend& backend, Progress& progress) {
  SkinVoxels out;
  out.bricks = backend.voxelize_skin(skin.grid, skin.mesh, progress, out.device_ms);
  const std::array<uint64_t, 3> counts = out.bricks.counts();
  for (int c = 0; c < 3; ++c) out.counts[c] = size_t(counts[size_t(c)]);
  return out;
}

AnatomyVoxels voxelize_anatomy(const Anatomy& anatomy, const SkinGroup& group, const GridSpec& grid,
                               const TraversalGraph& graph, Backend& backend, Progress& progress) {
  AnatomyVoxels out;
  for (size_t b = 0; b < anatomy.bones.size(); ++b)
    if (group.group_joint(anatomy.bones[b].skin, anatomy.bones[b].joint_index) >= 0) out.bones.push_back(int(b));
  if (anatomy.muscles.size() > 64)
    fail(ErrorKind::Input, anatomy.path + ": " + std::to_string(anatomy.muscles.size()) +
                               " muscles; aiw supports at most 64 per manifest");
  voxelize_muscles(anatomy, grid, graph, backend, progress, out);
  voxelize_anatomy_bones(anatomy, grid, graph, backend, out);
  return out;
}

VoxelGraph build_voxel_graph(const VoxelBricks& bricks) {
  VoxelGraph g;
  g.graph = build_traversal_graph(bricks);
  return g;
}

void assign_anatomy_classes(VoxelGraph& graph, AnatomyVoxels& anatomy) {
  assign_muscle_classes(graph.graph, anatomy.muscle_masks, graph.classes);
  anatomy.muscle_masks = {};
}

SkinBones skin_bones(const SkinGroup& group, const WeldedSkin& welded, const VoxelGraph& vg, const Anatomy* anatomy,
                     const AnatomyVoxels& av, const JointRules& rules, const std::string& label) {
  const Skin& skin = group.skeleton;
  const double width = welded.grid.width;
  SkinBones out;
  const double diag = glm::length(welded.mesh.bbox_max() - welded.mesh.bbox_min());
  const BindPose pose = joint_bind_positions(skin, diag, out.warnings, rules.rules.trust_bind_matrices);
  const SkeletonBones sk = build_bones(skin, pose, rules, skin_query(vg.graph));
  out.axis = sk.axis;
  out.median_bone_length = sk.median_bone_length / width;
  std::map<int, int> anatomy_of_joint;  // group joint -> anatomy bone
  for (int b : av.bones) anatomy_of_joint[group.group_joint(anatomy->bones[b].skin, anatomy->bones[b].joint_index)] = b;
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    JointReport jr{skin.joints[j].name, "", std::nullopt, "", std::nullopt, std::nullopt};
    const auto a = anatomy_of_joint.find(int(j));
    SolveBone sb;
    sb.joint = int(j);
    if (a != anatomy_of_joint.end()) {
      sb.anatomic = true;
      sb.anatomy_index = a->second;
      const size_t k = std::find(av.bones.begin(), av.bones.end(), a->second) - av.bones.begin();
      sb.sources = occupancy_sources(vg.graph, av.bone_occupancy[k]);
      jr.role = "anatomy bone";
      jr.anatomy_bone = anatomy->bones[a->second].name;
    } else {
      jr.role = joint_role_name(sk.role[j]);
      jr.rule = sk.rule[j];
      if (std::isfinite(sk.distance[j])) jr.distance_to_skin = sk.distance[j] / width;
      if (sk.role[j] != JointRole::Bone) {
        if (sk.role[j] == JointRole::NoVoxel) out.warnings.push_back(no_voxel_warning(label, skin.joints[j].name));
        out.joints.push_back(jr);
        continue;
      }
      sb.sources = segment_sources(vg.graph, sk.segments[j]);
      sb.segments = sk.segments[j];
    }
    jr.sources = sb.sources.size();
    if (sb.sources.empty()) {
      out.warnings.push_back(no_voxel_warning(label, skin.joints[j].name));
      jr.role = "no voxel in the skin";
    } else {
      out.bones.push_back(std::move(sb));
    }
    out.joints.push_back(jr);
  }
  for (int j : pose.repaired) out.repaired.push_back(skin.joints[j].name);
  return out;
}

VertexSamples sample_vertices(const VoxelGraph& vg, const WeldedSkin& welded, const SkinBones& bones, int neighbors) {
  VertexSamples out;
  out.component = connected_components(vg.graph, neighbors, out.components);
  std::vector<bool> sourced(out.components, false);
  for (const auto& b : bones.bones)
    for (uint32_t s : b.sources) sourced[out.component[s]] = true;
  out.sample = sample_voxels(vg.graph, welded.mesh.positions, out.component, sourced, out.moved);
  return out;
}

SkinDistances solve_skin_distances(const SkinGroup& group, const WeldedSkin& welded, const VoxelGraph& vg,
                                   const SkinBones& bones, const VertexSamples& samples, const Anatomy* anatomy,
                                   int neighbors, int candidates, const WeightOptions& weights, Backend& backend,
                                   Progress& progress) {
  DistanceProblem problem;
  problem.graph = &vg.graph;
  problem.neighbors = neighbors;
  const CandidatesChoice choice = choose_candidates(candidates, bones.bones.size(), weights.max_influences,
                                                    group.joint_sets, weights.method == WeightMethod::Heat);
  problem.candidates = choice.k;
  std::vector<std::string> bone_names;
  for (const auto& b : bones.bones) {
    std::vector<double> beta_row(anatomy ? anatomy->muscles.size() : 0, 0.0);
    if (b.anatomic) beta_row = anatomy->beta[b.anatomy_index];
    problem.class_costs.push_back(class_step_costs(vg.classes, beta_row));
    problem.sources.push_back(b.sources);
    bone_names.push_back(group.skeleton.joints[size_t(b.joint)].name);
  }
  SkinDistances out;
  out.solved = backend.solve_distances(problem, samples.sample, bone_names, progress, out.device_ms);
  out.solved.stats["candidates"] = choice.k;
  out.solved.stats["candidates_reason"] = choice.reason;
  out.problem = std::move(problem);
  mask_foreign_bones(group, welded.joint_set, bone_joints(bones), out.solved.sampled);
  return out;
}

// With --candidates: per vertex, the Eq. 2 weight of the bones beyond its row, as the prune needs it
// (candidate_tail.hpp); the report's distance stats say how many vertices were searched.
static std::vector<double> weights_left_out(const SkinGroup& group, const WeldedSkin& welded,
                                            const VertexSamples& samples, SkinDistances& distances,
                                            const SkinBones& skin_bones, const std::vector<double>& offsets,
                                            const WeightOptions& options) {
  if (distances.solved.kth.empty()) return {};
  LeftOutInput in;
  in.problem = &distances.problem;
  in.sampled = &distances.solved.sampled;
  in.kth = &distances.solved.kth;
  in.sample = &samples.sample;
  in.offsets = &offsets;
  in.allowed = allowed_bones(group, bone_joints(skin_bones));
  in.joint_set = &welded.joint_set;
  in.weights = options;
  in.threads = int(std::max(1u, std::thread::hardware_concurrency()));
  LeftOut lo = left_out_weight(in);
  distances.solved.stats["left_out"] = {{"vertices_searched", lo.searched}, {"voxels_settled", lo.settled}};
  return std::move(lo.tail);
}

// Per bone, the centres of its source voxels (the facing rule's directions, cpu/facing.hpp).
static std::vector<std::vector<glm::dvec3>> bone_points(const SkinBones& bones, const VoxelGraph& vg,
                                                        const GridSpec& grid) {
  std::vector<std::vector<glm::dvec3>> out;
  for (const SolveBone& b : bones.bones) {
    out.emplace_back();
    for (uint32_t s : b.sources) out.back().push_back(grid.center(grid.coord(vg.graph.voxel_of_compact[s])));
  }
  return out;
}

// Eq. 2 on the backend, then the two rig rules that reshape its blends (chain-boundaries, end-blends).
static void eq2_weights(const SkinGroup& group, const WeldedSkin& welded, const VertexSamples& samples,
                        SkinDistances& distances, const SkinBones& skin_bones, const std::vector<double>& offsets,
                        const WeightOptions& options, const RigRules& rules, Backend& backend, SkinWeights& out) {
  const std::vector<double> tail = weights_left_out(group, welded, samples, distances, skin_bones, offsets, options);
  out.weights =
      backend.weights(distances.solved.sampled, offsets, tail, int(skin_bones.bones.size()), options, out.device_ms);
  if (rules.chain_boundaries)
    sharpen_between_chains(out.weights, hierarchy_links(group.skeleton, bone_joints(skin_bones)), rules.chain_power,
                           options.prune);
  if (rules.end_blends)
    out.end_blended = blend_two_at_chain_ends(out.weights, group.skeleton, bone_joints(skin_bones), rules.end_power);
}

// The heat weights (cpu/heat_weights.hpp), on the CPU for both paths (one sparse factorisation); with
// --candidates K the rows are first completed where a bone beyond the K nearest could be chosen
// (heat_candidates.hpp; the report's distance stats say how many vertices were searched).
static void heat_branch(const SkinGroup& group, const WeldedSkin& welded, const VoxelGraph& vg,
                        const VertexSamples& samples, SkinDistances& distances, const SkinBones& skin_bones,
                        const std::vector<double>& offsets, const WeightOptions& options, SkinWeights& out) {
  const size_t bones = skin_bones.bones.size();
  const GridSpec& grid = welded.grid;
  HeatBones hb{{}, bone_points(skin_bones, vg, grid), {}};
  for (const SolveBone& b : skin_bones.bones) hb.segments.push_back(b.segments);
  if (options.chain_handover > 0) hb.links = hierarchy_links(group.skeleton, bone_joints(skin_bones));
  NearestSources sources(welded.mesh, hb.points);
  HeatRowsInput in;
  in.problem = &distances.problem;
  in.kth = &distances.solved.kth;
  in.sample = &samples.sample;
  in.component = &samples.component;
  in.offsets = &offsets;
  in.mesh = &welded.mesh;
  in.bones = &hb;
  in.width = grid.width;
  in.facing = options.facing;
  in.handover = options.chain_handover;
  in.tie = HeatConstants{}.tie;
  in.threads = int(std::max(1u, std::thread::hardware_concurrency()));
  if (!distances.solved.kth.empty()) {
    const HeatRows hr = complete_heat_rows(in, sources, distances.solved.sampled);
    distances.solved.stats["left_out"] = {{"vertices_searched", hr.searched}, {"voxels_settled", hr.settled}};
  }
  const std::vector<double> d = heat_distances(in, distances.solved.sampled);
  const std::vector<double> selection =
      heat_selection(welded.mesh, d, hb, sources, grid.width, options.facing, options.chain_handover);
  std::optional<SegmentOcclusion> occlusion;
  if (options.visibility) occlusion.emplace(welded.mesh);
  const BoneVisible visible =
      options.visibility ? bone_visibility(welded.mesh, vg.graph, sources, *occlusion) : BoneVisible{};
  out.weights = heat_weights(welded.mesh, d, selection, int(bones), grid.width, options.max_influences, 0, visible);
  if (out.weights.empty())
    out.fallback =
        "the heat weights' system could not be solved on this skin (degenerate triangles?); its "
        "weights are Eq. 2's (as --weights eq2)";
}

SkinWeights skin_weights(const SkinGroup& group, const WeldedSkin& welded, const VoxelGraph& vg,
                         const VertexSamples& samples, SkinDistances& distances, const SkinBones& skin_bones,
                         const WeightOptions& options, const RigRules& rules, Backend& backend) {
  const size_t bones = skin_bones.bones.size();
  const GridSpec& grid = welded.grid;
  const size_t nv = welded.mesh.positions.size();
  std::vector<double> offsets(nv, 0.0);  // vertex to its sample voxel's centre, voxel widths
  for (size_t v = 0; v < nv; ++v)
    if (samples.sample[v] >= 0) {
      const glm::dvec3 centre = grid.center(grid.coord(vg.graph.voxel_of_compact[size_t(samples.sample[v])]));
      offsets[v] = glm::length(glm::dvec3(welded.mesh.positions[v]) - centre) / grid.width;
    }
  SkinWeights out;
  if (options.method == WeightMethod::Heat)
    heat_branch(group, welded, vg, samples, distances, skin_bones, offsets, options, out);
  if (options.method != WeightMethod::Heat || out.weights.empty())
    eq2_weights(group, welded, samples, distances, skin_bones, offsets, options, rules, backend, out);
  out.per_bone_vertices.assign(bones, 0);
  for (const auto& w : out.weights)
    for (int i = 0; i < w.count; ++i) ++out.per_bone_vertices[w.bone[i]];
  return out;
}

void scatter_influences(const GltfDocument& doc, const SkinGroup& group, const WeldedSkin& welded,
                        const SkinBones& bones, const SkinWeights& weights, int max_influences,
                        std::vector<PrimitiveInfluences>& influences) {
  const int k = max_influences > 4 ? kMaxInfluences : 4;
  for (size_t pi = 0; pi < welded.prims.size(); ++pi) {
    PrimitiveInfluences& out = influences[welded.prims[pi]];
    const auto& local = group.local[size_t(group.position_of(doc.primitives[size_t(welded.prims[pi])].skin))];
    out.k = k;
    const auto& map = welded.remap[pi];
    out.joints.assign(map.size(), {});
    out.weights.assign(map.size(), {});
    for (size_t v = 0; v < map.size(); ++v) {
      const VertexWeights& w = weights.weights[map[v]];
      for (int i = 0; i < w.count; ++i) {
        out.joints[v][i] = uint16_t(local[size_t(bones.bones[w.bone[i]].joint)]);
        out.weights[v][i] = w.weight[i];
      }
    }
  }
}

}  // namespace aiw
