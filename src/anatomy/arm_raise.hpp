// Raising a humanoid's arm the way the shoulder example does (docs/shoulder.md, `raise_arm`), for any
// skeleton that rig/humanoid.hpp reads, as a pose file (rig/posing.hpp; `aiw preview --pose`).
//
// The example raises a hanging arm to 150 degrees of abduction: 100 at the glenohumeral joint and 50
// scapulothoracic (the 2:1 scapulohumeral rhythm), all about the body's front-to-back axis. A game
// character's arm does not hang at rest (T-pose: 90 degrees, A-pose: about 45), so the rotation applied
// is what is left to 150 degrees of elevation: delta = 150 - (the upper arm's rest elevation in the
// coronal plane), split the same way: a third at the clavicle joint (the example's clavicle and scapula
// shares together: game rigs have no scapula joint), two thirds at the upper arm; a rig without a
// clavicle joint turns the upper arm by all of delta. Rotations are about the character's anterior axis
// (as the fit found it), each joint's own local axis computed from its rest frame, so the arm rises
// sideways and up whatever the joints' local axes are.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/gltf_io.hpp"
#include "rig/humanoid.hpp"
#include "rig/posing.hpp"

namespace aiw {

struct ArmRaiseOptions {
  std::string side = "right";  // right | left | both
  double elevation_deg = 150;  // final elevation of the upper arm (0: hanging)
};

struct ArmRaiseJoint {
  int node = -1;  // glTF node
  std::string name;
  double degrees = 0;  // signed, about local_axis
  glm::dvec3 local_axis{0, 0, 1};
};

struct ArmRaise {
  std::vector<ArmRaiseJoint> joints;      // clavicle (if any) and upper arm, per raised side
  double rest_elevation_deg[2] = {0, 0};  // right, left
  nlohmann::json pose_file() const;       // {"aiw_pose": 1, "rotations": {...}}
  // The rest pose with the raise applied at fraction f of its full angle.
  std::vector<NodePose> pose(const GltfDocument& doc, double fraction = 1.0) const;
};

// Throws what analyse_humanoid throws, and Error(Bind) when the side has no upper arm.
ArmRaise plan_arm_raise(const GltfDocument& doc, const Humanoid& h, int skin, const std::vector<glm::dvec3>& joints,
                        const ArmRaiseOptions& options);

}  // namespace aiw
