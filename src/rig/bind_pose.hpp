// Joint positions of a glTF skin in bind space (docs/method.md, "Bones from a glTF skeleton (GVB mode)").
//
// A joint's bind position is inverse(inverse_bind) * origin. Some files carry placeholder inverse bind
// matrices (e.g. a pure scale, which puts the joint at the origin). For a consistent rig the map from the
// rest pose to bind space, M_j = inverse(inverse_bind_j) * inverse(rest_world_j), is the same for every
// joint. We take the M_j that predicts the bind positions of the most joints (within a tolerance) as the
// consensus; when more than half the joints agree with it, a joint that disagrees is moved to the consensus
// prediction M * rest_world_j * origin and named in a warning, if its matrix is a placeholder: it puts the
// joint at the origin, or it is a pure scale (no rotation, no translation). Consistent matrices are trusted
// even where they disagree with the rest pose (rule "trust-bind-matrices", docs/method.md "Rigs of real game
// characters" rule 1: in game files the nodes' rest pose is often a posed frame, and taking a foot from it
// moves it out of the mesh). With `placeholders_only` false, every disagreeing joint is repaired (the rule
// off). When no consensus holds for more than half the joints, the matrices are trusted as they are.
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "io/gltf_io.hpp"

namespace aiw {

struct BindPose {
  std::vector<glm::dvec3> position;    // per joint of the skin, bind space
  std::vector<glm::dmat4> bind_world;  // per joint: its frame in bind space (inverse of the inverse bind matrix)
  std::vector<int> repaired;           // joints whose inverse bind matrix contradicted the rest pose
};

// `scale` is a length of the model (e.g. its bounding-box diagonal); the agreement tolerance is 1% of it.
BindPose joint_bind_positions(const Skin& skin, double scale, std::vector<std::string>& warnings,
                              bool placeholders_only = true);

// Whether an inverse bind matrix is a placeholder: it puts the joint within `tol` of the origin, or its
// linear part is diagonal and its translation zero.
bool placeholder_inverse_bind(const glm::dmat4& inverse_bind, double tol);

}  // namespace aiw
