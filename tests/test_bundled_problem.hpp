// The distance problem of a bundled rigged model, for the solvers' tests: its first skin's primitives
// voxelized at a test resolution, the weighted joints' segment sources (GVB), every bone with the same
// step costs unless `metrics` > 1, when the graph gets random muscle classes and bone b takes the b-th
// of `metrics` beta columns (the AIW case of several metric groups).
#pragma once
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/grid.hpp"
#include "cpu/anatomic_distance.hpp"
#include "cpu/voxelize.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/sources.hpp"
#include "rig/bind_pose.hpp"
#include "rig/bones.hpp"

namespace aiw::test {

struct BundledProblem {
  MuscleClasses classes;
  TraversalGraph graph;
  DistanceProblem problem;
};

inline std::unique_ptr<BundledProblem> bundled_problem(const std::string& file, int resolution, int metrics = 1) {
  const GltfDocument doc = load_gltf(file);
  TriMesh mesh;
  const int skin_index = doc.primitives.empty() ? 0 : doc.primitives[0].skin;
  for (const auto& p : doc.primitives)
    if (p.skin == skin_index) mesh.append(TriMesh{p.positions, p.triangles});
  auto out = std::make_unique<BundledProblem>();
  const GridSpec grid = make_grid(mesh.bbox_min(), mesh.bbox_max(), resolution);
  const auto cls = voxelize_skin(grid, mesh);
  std::vector<uint64_t> masks;
  std::mt19937 rng{uint32_t(resolution)};
  if (metrics > 1) {  // three overlapping "muscles" in slabs across the grid
    masks.resize(size_t(grid.count()));
    for (int64_t i = 0; i < grid.count(); ++i) masks[size_t(i)] = uint64_t(grid.coord(i).z / 5 % 4) & 3;
  }
  out->graph = build_traversal_graph(grid, cls, masks, out->classes);
  const Skin& skin = doc.skins[size_t(skin_index)];
  std::vector<std::string> warnings;
  const BindPose pose = joint_bind_positions(skin, glm::length(mesh.bbox_max() - mesh.bbox_min()), warnings);
  const SkeletonBones sk = build_bones(skin, pose, {}, skin_query(out->graph));
  DistanceProblem& p = out->problem;
  p.graph = &out->graph;
  std::vector<std::vector<std::array<uint32_t, 3>>> columns;
  for (int m = 0; m < metrics; ++m)
    columns.push_back(class_step_costs(out->classes, {0.5 * double(m), 0.25 * double(rng() % 5)}));
  for (size_t j = 0; j < skin.joints.size(); ++j)
    if (sk.role[j] == JointRole::Bone) {
      auto s = segment_sources(out->graph, sk.segments[j]);
      if (s.empty()) continue;
      p.sources.push_back(std::move(s));
      p.class_costs.push_back(columns[p.sources.size() % size_t(metrics)]);
    }
  return out;
}

}  // namespace aiw::test
