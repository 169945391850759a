// The file's bone axis (docs/method.md, "Rigs of real game characters", rule 5). Exporters orient every joint's
// frame the same way along its bone: Blender's bones point along local +Y (so every FBX2glTF export of a Blender
// rig does), Fox's along +X. Where a file has such an axis, a joint whose bone the skeleton does not draw (a
// childless joint, or a hub whose children all lie off its axis) can be extended along it.
//
// Detection: for every joint with exactly one child node (a child joint or a tip node) at a non-zero offset,
// the signed local axis of its bind frame closest to the direction of that child; when at least 3 such joints
// exist and at least 90 % of them point at their child along the same signed axis (|cos| > 0.95), that axis is
// the file's bone axis. Otherwise the file has none (CesiumMan).
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace aiw {

struct BoneAxis {
  bool found = false;
  int axis = -1;             // 0, 1, 2: local x, y, z of the joints' bind frames
  int sign = 1;              // +1 or -1
  int joints = 0;            // joints with exactly one child node
  int agreeing = 0;          // of which point at it along the chosen signed axis
  std::string name() const;  // "+Y", "-X", ..., or "none"
  // The axis of joint j's bind frame in bind space (unit length).
  glm::dvec3 direction(const glm::dmat4& bind_world) const;
};

// `children[j]`: bind positions of joint j's child nodes (child joints and tip nodes); `bind_world[j]`: its frame.
BoneAxis detect_bone_axis(const std::vector<glm::dmat4>& bind_world,
                          const std::vector<std::vector<glm::dvec3>>& children);

}  // namespace aiw
