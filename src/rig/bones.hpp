// Bones from a glTF skeleton: which joints get weight and which voxels are each one's sources (docs/method.md,
// "Bones from a glTF skeleton (GVB mode)" and "Rigs of real game characters").
//
// Every joint gets a role and the rule that decided it (both go into the bind report). In order:
//  - IK and pole targets (name contains "pole" or "target", any case) get no weight and mark nothing.
//  - End markers (name ends in "end", any case) get no weight but still end their parent's segment.
//  - far-joints: a joint whose bind position is farther than half the median bone length from every
//    traversable voxel gets no weight (roots, hubs and controllers beside the body), and so does a joint with
//    child joints that lies outside the skin under a joint dropped so, unless one of its child joints lies along
//    the file's bone axis (then it continues a limb into the skin, as a wrist above a skinned hand does, rather
//    than being a hub whose children hang off it).
//  - Bone i = the segments from joint i to each of its child joints (IK targets aside).
//  - A joint without child joints ends at its tip nodes (tip-nodes: segments to each), else runs along the
//    file's bone axis (bone-axis), else continues its parent's direction, until it leaves the skin.
//  - bone-axis: a joint inside the skin none of whose child nodes lies along the file's bone axis also gets
//    a segment along the axis until it leaves the skin, stopping one voxel before any other weighted joint.
//  - near-joints: a joint whose segments cross no traversable voxel but which lies within the far-joints
//    distance of one takes that nearest voxel as its source (thin legs, tails, ears). With the rule off, a
//    leaf outside the skin gets no weight, and any other joint whose segments cross nothing gets none either.
//  - --exclude-joints patterns remove joints from the weighted set (they still end their parent's segment);
//    --include-joints patterns force joints in, overriding every rule (an included joint whose segments cross
//    nothing takes the nearest voxel at any distance). Patterns are case-insensitive globs with * and ?.
#pragma once
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "io/gltf_io.hpp"
#include "rig/bind_pose.hpp"
#include "rig/bone_axis.hpp"
#include "rig/rig_rules.hpp"

namespace aiw {

struct JointRules {
  std::vector<std::string> include;  // glob patterns
  std::vector<std::string> exclude;
  RigRules rules;
};

struct Segment {
  glm::dvec3 a, b;  // a == b for a point
};

enum class JointRole { Bone, EndMarker, IkTarget, Excluded, LeafOutsideSkin, FarOutside, NoVoxel };
const char* joint_role_name(JointRole role);

// What the rules need to know about the skin's traversable voxels (bind space).
struct SkinQuery {
  std::function<bool(const glm::dvec3&)> inside;             // p lies in a traversable voxel
  std::function<bool(const std::vector<Segment>&)> crosses;  // the segments pass through a traversable voxel
  // The centre of the traversable voxel nearest to p within max_distance, if any.
  std::function<bool(const glm::dvec3& p, double max_distance, glm::dvec3& centre)> nearest;
  double voxel = 1.0;       // voxel width
  double step = 0.25;       // marching step of rays (a fraction of a voxel)
  double max_length = 1e9;  // rays never run longer
};

struct SkeletonBones {
  std::vector<JointRole> role;                 // per joint of the skin
  std::vector<std::string> rule;               // per joint: the rule(s) that decided its role and segments
  std::vector<std::vector<Segment>> segments;  // per joint: its bone's segments (empty unless role == Bone)
  std::vector<double> distance;                // per joint: from its bind position to the skin (0 inside, inf far)
  BoneAxis axis;                               // the file's bone axis (found == false: none, or the rule off)
  double median_bone_length = 0;               // over joint -> child joint and joint -> tip node offsets
  double far_distance = 0;                     // the far-joints / near-joints distance: half of it
};

// Case-insensitive glob match with * and ?.
bool glob_match(const std::string& pattern, const std::string& text);

// The roles and segments of every joint of `skin`, whose bind pose is `pose`.
SkeletonBones build_bones(const Skin& skin, const BindPose& pose, const JointRules& rules, const SkinQuery& query);

}  // namespace aiw
