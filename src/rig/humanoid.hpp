// Is this skeleton a standing humanoid, and which joint is which (docs/anatomy-fit.md)?
//
// Roles come from a name preset (joint_map.hpp; `--rig auto` takes the one that matches most joints),
// or, when no preset gives a torso and an arm, from the hierarchy alone:
//   - limb pairs: two children of one joint whose main chains (each time the child with the largest
//     subtree) have the same number of joints, mirror each other across the plane between them (within
//     15% of the chain's length) and are long (at least 20% of the skeleton's size);
//   - a humanoid has a leg pair at one joint (the hips) and an arm pair at a descendant (the chest); the
//     joints between them are the spine; the chest's other child chain is the neck and head;
//   - along a leg, the thigh is the first joint whose segment is at least 25% of the leg, then shank,
//     foot, toes; along an arm, the upper arm is the first such joint (a shorter one before it is the
//     clavicle), then forearm and hand, the hand's descendants are fingers.
// A `--map` file then overrides roles. Joints named as end markers ("...end") or IK targets ("pole",
// "target") are never limbs.
//
// Orientation: up is the torso's axis (hips to neck). Anterior, in this order: the toes (ball of the
// foot ahead of the ankle); the skin of the feet (the mass of a foot lies ahead of its ankle); the
// names' sides (left to right is the right vector); glTF's convention (+Z). Right = anterior x up.
// Every sided role is then set from the geometry, so a file whose "Left" chain is on the right still
// gets right-side anatomy in its right arm.
//
// Refusals (Error(Bind), with what was found and the advice to bind without --anatomy): no torso (no
// lower and upper torso joint) or no arm; legs that do not hang from the hips within 35 degrees of the
// torso's downward direction (quadrupeds, dinosaurs: their spine is horizontal); a head below the neck.
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "io/gltf_io.hpp"
#include "rig/joint_map.hpp"

namespace aiw {

struct RigOptions {
  std::string rig = "auto";  // auto | hierarchy | a preset name
  std::string map_file;      // --map, optional
  std::string map_json;      // or the map's JSON text (the service's "map" option), optional
};

struct Humanoid {
  RoleMap roles;       // sides resolved (_r is the character's right)
  std::string method;  // "preset quaternius", "hierarchy", "... + map joints.json"
  glm::dvec3 up{0, 1, 0}, anterior{0, 0, 1}, right{-1, 0, 0};
  std::string facing;       // what set `anterior`: toes, feet, names, convention
  std::vector<int> extras;  // joints with no role
  std::vector<std::string> notes;
  int role_joint(const std::string& role) const;  // the (first) joint of a role, -1 when none
  bool has(const std::string& role) const { return role_joint(role) >= 0; }
};

// `joints`: bind positions of the skin's joints. `skin_vertices`: the skin (bind space), used only to
// find the front from the feet when the rig has no toes. Throws Error(Bind) for a skeleton that is not
// a standing humanoid (see above), Error(Usage) for an unknown --rig, Error(Input) for a bad --map.
Humanoid analyse_humanoid(const Skin& skin, const std::vector<glm::dvec3>& joints,
                          const std::vector<glm::vec3>& skin_vertices, const RigOptions& options);

// The hierarchy fallback alone: roles with provisional sides (_r/_l by name tokens where the names
// have them), or empty when the skeleton has no humanoid structure; `why` says what is missing.
RoleMap hierarchy_roles(const Skin& skin, const std::vector<glm::dvec3>& joints, std::string& why);

}  // namespace aiw
