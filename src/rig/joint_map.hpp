// Joint correspondence for the anatomy fit (docs/anatomy-fit.md, "Which joint is which"): which joint of
// a character's skin plays which part in a human skeleton.
//
// Roles. Axial: hips, spine (any number, from the hips up), neck (any number), head, head_end, jaw,
// and spine_t12 / spine_t1 for rigs whose torso joints sit on those vertebrae (the shoulder example).
// Per side (suffix _r or _l): clavicle, scapula, upper_arm, forearm, hand, fingers (any number),
// hand_end, wrist_end (an end marker at the wrist), thigh, shank, foot, toes, toe_end. A joint with no
// role is an "extra" (twist, IK, root, props): the fit gives it no anatomy and the bind weights it by
// its segments as before.
//
// Name presets (case-insensitive; a namespace before the last ':' or '|' is ignored, "mixamorig:Hips"
// is "Hips"): mixamo (Hips, Spine1, LeftArm, LeftUpLeg, LeftToeBase, ...), unreal (pelvis, spine_01,
// clavicle_l, upperarm_l, calf_l, ball_l, ...), unity / vrm (Hips, Chest, LeftUpperArm, LeftLowerLeg,
// LeftToes, VRoid's J_Bip_L_UpperArm, ...), rigify (DEF-spine.001, DEF-upper_arm.L, DEF-shin.L, ...),
// quaternius (Hips, Abdomen, Torso, Chest, UpperArm.L, LowerLeg.L, ...), anatomical (thorax, clavicle,
// scapula, humerus, forearm, femur, tibia, ...), and generic: a side token (.L .R _l _r -L L_ Left
// Right ...) plus a body word (shoulder, upperarm, forearm, hand, thigh, shin, calf, foot, toe, spine,
// chest, neck, head, ...). `--map FILE.json` sets roles by hand on top of any of them:
//   { "aiw_joint_map": 1, "joints": { "upper_arm_r": "Bip01_R_UpperArm", "spine": ["Bip01_Spine", "Bip01_Spine1"] } }
// Sides from names are only provisional: the fit sets right and left from the geometry (humanoid.hpp).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "io/gltf_io.hpp"

namespace aiw {

// role -> skin joint indices (one for most roles; several, root first, for spine, neck and fingers_*)
using RoleMap = std::map<std::string, std::vector<int>>;

// Every role name a map file may use, in a fixed order (sided roles with _r and _l).
const std::vector<std::string>& rig_roles();
bool role_is_multi(const std::string& role);  // spine, neck, fingers_r, fingers_l

// Preset names in the order `--rig auto` tries them.
const std::vector<std::string>& rig_preset_names();

// The roles the named preset gives the skin's joints ("unity" and "vrm" are one preset). Throws
// Error(Usage) for an unknown preset name, listing the presets.
RoleMap match_preset(const Skin& skin, const std::string& preset);

// The preset that matches the most joints (ties: the earlier one), and its roles.
std::pair<std::string, RoleMap> best_preset(const Skin& skin);

// Reads a --map file and applies it on top of `roles` (a role it names replaces the preset's). Throws
// Error(Input) naming the file for bad JSON, an unknown role or a joint the skin does not have (with
// similar names).
void apply_map_file(const Skin& skin, const std::string& path, RoleMap& roles);
// The same for a map's JSON text (a service job's "map" option); `label` names it in messages.
void apply_joint_map(const Skin& skin, const std::string& text, const std::string& label, RoleMap& roles);

// The name with any namespace ("mixamorig:", "Armature|") removed.
std::string strip_namespace(const std::string& name);

}  // namespace aiw
