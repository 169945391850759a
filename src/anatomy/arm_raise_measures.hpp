// The shoulder example's measures (docs/shoulder.md) that apply to any humanoid whose arm is raised by
// anatomy/arm_raise.hpp, for comparing binds (GVB, AIW) of one character:
//   - chest skin dragged along: RMS displacement, rest -> raised, of the skin vertices whose nearest
//     fitted bone at rest is a thorax bone (the fitted anatomy's bones named "Thorax..."; the thorax does
//     not move in the raise, so ideally 0);
//   - enclosed volume, raised / rest (the divergence-theorem volume of every skinned primitive of the
//     skeleton; for a body made of open, overlapping parts it is a consistent figure, not a true volume);
//   - top of the shoulder: the skin within R of the GH joint (the upper arm's joint) and above it, mean
//     change of its distance to the moved GH centre (negative: the shoulder caves in). R is the
//     example's 60 mm scaled by the character's height over the template's (1708 mm).
// Distances are reported in the skin's units and also relative to the character's height.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "anatomy/arm_raise.hpp"
#include "io/anatomy_manifest.hpp"

namespace aiw {

struct ArmRaiseMeasures {
  std::string file;
  double height = 0;  // of the skin along up, skin units
  size_t thorax_vertices = 0;
  double thorax_drag_rms = 0;  // skin units
  double volume_ratio = 0;
  size_t cap_vertices = 0;
  double cap_distance_change = 0;  // skin units
  nlohmann::json to_json() const;
};

// `bound`: a bind of the character (its weights are used); `anatomy`: the fitted anatomy loaded against
// it (for the thorax region); the raise from plan_arm_raise on the same skeleton.
ArmRaiseMeasures measure_arm_raise(const GltfDocument& bound, const Anatomy& anatomy, const Humanoid& h,
                                   const ArmRaise& raise, int skin);

}  // namespace aiw
