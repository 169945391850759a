// The stages of one bind of a group of skins over one skeleton (pipeline/skin_groups.hpp: one grid for all
// of them), in the order pipeline/bind.cpp runs them. Each is a function that
// takes what the stages before it made and returns its result with its statistics; the report
// (pipeline/report.hpp) is built from those, in one place. The heavy stages run on a Backend.
//
//   weld vertices        -> WeldedSkin      the group's primitives merged, welded by exact position; the grid
//   voxelize skin        -> SkinVoxels      stage 1 of docs/method.md: Exterior / Interior / Boundary, by bricks
//   build voxel graph    -> VoxelGraph      the traversable voxels
//   voxelize anatomy     -> AnatomyVoxels   (AIW) muscle bit masks per traversable voxel, bone occupancies;
//                                           then the graph's muscle classes (assign_anatomy_classes)
//   bones from skeleton  -> SkinBones       which joints carry weight (the rig rules), and their source voxels
//   sample voxels        -> VertexSamples   the voxel each welded vertex reads its distances at
//   anatomic distance    -> SolveOutput     Eq. 1 per bone, at the sampled voxels (a vertex reaches only the
//                                           bones of its own skin's joints)
//   weights              -> SkinWeights     Eq. 2 per welded vertex, then the chain-boundaries rule
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/grid.hpp"
#include "core/mesh.hpp"
#include "core/progress.hpp"
#include "core/voxel_bricks.hpp"
#include "cpu/anatomic_distance.hpp"
#include "cpu/voxelize.hpp"
#include "cpu/weights.hpp"
#include "io/anatomy_manifest.hpp"
#include "io/gltf_io.hpp"
#include "pipeline/backend.hpp"
#include "pipeline/skin_groups.hpp"
#include "pipeline/solve.hpp"
#include "rig/bones.hpp"

namespace aiw {

// "weld vertices": the group's primitives merged, with vertices welded by exact position (and joint set: a
// vertex of a skin with other joints than its neighbour's stays apart, since it may take weight only from its
// own skin's joints), and its grid.
struct WeldedSkin {
  TriMesh mesh;                              // welded positions, triangles over them
  std::vector<int> prims;                    // indices into doc.primitives
  std::vector<std::vector<uint32_t>> remap;  // per prim: vertex -> welded vertex
  std::vector<int> joint_set;                // per welded vertex: SkinGroup::joint_set of its skin
  size_t input_vertices = 0;                 // vertices of the primitives before welding
  GridSpec grid;                             // make_grid over the welded mesh at the bind's resolution
};
// Throws Error(Input) for a bad mesh, Error(Device) when the grid does not fit the backend's device (with the
// labels of the `labels_k` nearest bones per voxel, 0 for none: Backend::check_fits).
WeldedSkin weld_skin(const GltfDocument& doc, const SkinGroup& group, int resolution, const Backend& backend,
                     const std::string& label, int labels_k = 0);

// "voxelize skin": stage 1 for the welded skin, kept as the 4^3 bricks that hold a non-exterior voxel
// (core/voxel_bricks.hpp), so its memory follows the body, not the grid's box.
struct SkinVoxels {
  VoxelBricks bricks;
  size_t counts[3] = {0, 0, 0};  // voxels per VoxelClass (exterior, interior, boundary)
  double device_ms = 0;
};
SkinVoxels voxelize_skin_stage(const WeldedSkin& skin, Backend& backend, Progress& progress);

// "voxelize anatomy" (AIW): the anatomy bones of this skin as occupancies, the muscles as a bit mask per
// traversable voxel of the graph (bit m: muscle m contains it).
struct MuscleVoxels {
  std::string name;
  size_t voxels = 0;  // inside the skin
};
struct AnatomyVoxels {
  std::vector<int> bones;                       // anatomy bone indices that drive a joint of the group
  std::vector<WindowOccupancy> bone_occupancy;  // per bones[i]
  std::vector<uint64_t> muscle_masks;           // per compact voxel; empty when no muscle matters (and once
                                                // assign_anatomy_classes has used them)
  std::vector<MuscleVoxels> muscles;            // per muscle, when `bones` is not empty
  double device_ms = 0;
};
// Throws Error(Input) for more than 64 muscles and for a mesh outside the skin.
AnatomyVoxels voxelize_anatomy(const Anatomy& anatomy, const SkinGroup& group, const GridSpec& grid,
                               const TraversalGraph& graph, Backend& backend, Progress& progress);

// "build voxel graph": the traversable voxels of the skin (muscle classes all 0 until the anatomy's).
struct VoxelGraph {
  TraversalGraph graph;
  MuscleClasses classes;
};
VoxelGraph build_voxel_graph(const VoxelBricks& bricks);
// The graph's muscle classes from the anatomy's masks (which it then frees).
void assign_anatomy_classes(VoxelGraph& graph, AnatomyVoxels& anatomy);

// "bones from the skeleton": per joint of the group's skeleton its role and the rule that decided it
// (rig/bones.hpp), and the bones of the solve with their sources.
struct SolveBone {  // one weighted joint
  int joint = -1;   // group joint
  bool anatomic = false;
  int anatomy_index = -1;
  std::vector<uint32_t> sources;  // compact voxels
  std::vector<Segment> segments;  // the rig rules' segments that gave the sources (mesh units); none for anatomy
};
struct JointReport {
  std::string name, role;                  // role: joint_role_name, "anatomy bone" or "no voxel in the skin"
  std::optional<std::string> rule;         // the rig rule(s) that decided the role (not for an anatomy bone)
  std::string anatomy_bone;                // the anatomy bone's name, for an anatomy bone
  std::optional<size_t> sources;           // source voxels, for a joint that could carry weight
  std::optional<double> distance_to_skin;  // voxel widths from its bind position to the skin, when finite
};
struct SkinBones {
  std::vector<SolveBone> bones;
  std::vector<JointReport> joints;    // per joint of the group's skeleton
  std::vector<std::string> repaired;  // joints whose inverse bind matrix was replaced by the rest pose
  BoneAxis axis;                      // the file's bone axis (rig/bone_axis.hpp)
  double median_bone_length = 0;      // voxel widths
  std::vector<std::string> warnings;
};
// Throws Error(Bind) when no joint can carry weight.
SkinBones skin_bones(const SkinGroup& group, const WeldedSkin& welded, const VoxelGraph& graph, const Anatomy* anatomy,
                     const AnatomyVoxels& anatomy_voxels, const JointRules& rules, const std::string& label);

// "sample voxels of the vertices".
struct VertexSamples {
  uint32_t components = 0;          // connected components of the graph
  std::vector<uint32_t> component;  // per compact voxel: its connected component (pipeline/sampling.hpp)
  std::vector<int32_t> sample;      // per welded vertex: compact voxel, or -1
  size_t moved = 0;                 // vertices that read a voxel other than their own
};
VertexSamples sample_vertices(const VoxelGraph& graph, const WeldedSkin& welded, const SkinBones& bones, int neighbors);

// "anatomic distance": Eq. 1 per bone at the sampled voxels. Where the group's skins list different joints,
// a vertex may only take weight from its own skin's joints: the other bones are unreached for it.
struct SkinDistances {
  SolveOutput solved;
  double device_ms = 0;
  DistanceProblem problem;  // what was solved (its bones' costs and sources: pipeline/candidate_tail.hpp)
};
SkinDistances solve_skin_distances(const SkinGroup& group, const WeldedSkin& welded, const VoxelGraph& graph,
                                   const SkinBones& bones, const VertexSamples& samples, const Anatomy* anatomy,
                                   int neighbors, int candidates, const WeightOptions& weights, Backend& backend,
                                   Progress& progress);

// "weights": per welded vertex, the heat weights or Eq. 2 (then rule chain-boundaries, pipeline/chain_weights.hpp:
// the sharper hand-over between bones far apart in the skeleton, and end-blends); how many vertices each bone
// weights.
struct SkinWeights {
  std::vector<VertexWeights> weights;     // per welded vertex
  std::vector<size_t> per_bone_vertices;  // per bone of the solve
  std::vector<size_t> end_blended;        // per bone: its vertices that rule end-blends changed (empty: rule off)
  std::string fallback;                   // why the heat weights gave way to Eq. 2 (empty: they did not)
  double device_ms = 0;
};
// options.method (resolved, not Auto): Heat runs cpu/heat_weights.hpp on the CPU on either path; Eq2 runs
// Eq. 2 on the backend, then the rules chain-boundaries and end-blends (with --candidates it adds what the
// prune searched to distances.solved.stats, "left_out").
SkinWeights skin_weights(const SkinGroup& group, const WeldedSkin& welded, const VoxelGraph& graph,
                         const VertexSamples& samples, SkinDistances& distances, const SkinBones& bones,
                         const WeightOptions& options, const RigRules& rules, Backend& backend);

// The new influences of the group's primitives, in the input's vertex order, each with its own skin's joint
// indices.
void scatter_influences(const GltfDocument& doc, const SkinGroup& group, const WeldedSkin& welded,
                        const SkinBones& bones, const SkinWeights& weights, int max_influences,
                        std::vector<PrimitiveInfluences>& influences);

// Everything one group's bind made, for the report.
struct SkinBind {
  std::vector<int> skins;  // SkinGroup::skins
  std::string name;        // the first skin's
  int resolution = 0;
  bool anatomy = false;  // an anatomy manifest was given
  bool on_device = false;
  WeldedSkin welded;
  SkinVoxels voxels;
  AnatomyVoxels anatomy_voxels;
  VoxelGraph graph;
  SkinBones bones;
  VertexSamples samples;
  SkinDistances distances;
  SkinWeights weights;
  std::vector<std::string> warnings;  // in the order the stages gave them
};

}  // namespace aiw
