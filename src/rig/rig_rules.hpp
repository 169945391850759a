// The switchable rules that decide which voxels each joint of a game rig owns (docs/method.md, "Rigs of real
// game characters"). Each is general (it reads the rig's structure and the skin's voxels, never a file's or a
// joint's name) and on by default; `aiw bind --disable-rules NAME,...` turns rules off for a user who knows
// better, and --include-joints/--exclude-joints override every rule for single joints.
#pragma once
#include <string>
#include <vector>

namespace aiw {

struct RigRules {
  bool trust_bind_matrices = true;  // "trust-bind-matrices": repair only placeholder inverse bind matrices
  bool tip_nodes = true;            // "tip-nodes": a joint without child joints ends at its tip nodes
  bool far_joints = true;           // "far-joints": joints far outside the skin get no weight
  bool near_joints = true;          // "near-joints": joints near the skin take the nearest voxel
  bool bone_axis = true;            // "bone-axis": the file's bone axis extends joints with no child along it
  bool axis_children = true;        // "axis-children": heat weights only: a joint with a child along the bone axis
                                    // gets segments to such children only (Blender's one tail per bone)
  bool chain_boundaries = true;     // "chain-boundaries": sharper hand-over between separate root chains
  double chain_power = 2.0;         // its sharpness (pipeline/chain_weights.hpp); 1 is the rule off
  bool end_blends = true;           // "end-blends": at a chain's end a vertex blends two bones, not three
  double end_power = 6.0;           // its sharpness at a wide end (pipeline/end_blends.hpp); 1: no sharpening
};

// Every rule's name, in the order above.
const std::vector<std::string>& rig_rule_names();

// Turns off the named rules ("all" turns off every one). Throws aiw::Error(Usage) naming an unknown rule.
void disable_rig_rules(RigRules& rules, const std::vector<std::string>& names);

}  // namespace aiw
