// The template skeleton, computed once from the template's bone meshes (`aiw_template joints`), in
// BodyParts3D millimetres. Rules (the arm hangs, the palm faces forward; "up" is +Z, the right side -X):
//   hip_r/l      centre of the least-squares sphere through the femur's vertices within 30 mm of its
//                highest vertex (the head; the greater trochanter lies farther away)
//   hip_mid      midpoint of hip_r and hip_l
//   knee_r/l     midpoint of the femoral epicondyles: the extreme medial and lateral vertices among the
//                femur's lowest 5%; axis knee_*: lateral -> medial epicondyle
//   ankle_r/l    midpoint of the malleoli: the lowest vertex of the tibia's medial half (medial
//                malleolus) and of the fibula (lateral malleolus); axis ankle_*: between them
//   toe_r/l      ball of the foot: centroid of the most anterior 4% of the foot proper (metatarsal heads)
//   toe_tip_r/l  the most anterior vertex of the toes
//   sc_r/l, ac_r/l   centroids of the clavicle's most medial and most lateral 5% of vertices
//   gh_r/l       the same for the humerus (the humeral head)
//   elbow_r/l    midpoint of the humeral epicondyles (extreme medial/lateral among the lowest 5%); axis
//   wrist_r/l    midpoint of the lowest vertices of radius and ulna (the styloid processes); axis
//   hand_tip_r/l the lowest vertex of the fingers (tip of the middle finger)
//   levels       C1..L5: centre of the vertebral body, the centroid of the vertebra's most anterior 30%
//                (by y) of vertices; S1: centroid of the sacrum's top 5%
//   t1, t12      centroids of the whole T1 and T12 vertebrae on the midline (the shoulder example's rule)
//   neck_base    midpoint of the C7 and T1 body centres
//   head         centroid of the atlas (C1) on the midline (the head's pivot)
//   head_top     the skull's highest vertex, on the midline
// Then the segments with their girth (template_girth.hpp) and every part's segment and blend list: a
// bone is carried by the segment of its group; a muscle by the segment of the bone nearest to most
// of its vertices, and it blends over every segment one of whose bones lies within 10 mm of it or is
// the nearest bone of at least 5% of its vertices.
#pragma once
#include <functional>
#include <string>

#include "anatomy/template.hpp"

namespace aiw {

// Sphere fit, centroid of extremes: shared with the shoulder example's rules.
glm::dvec3 centroid_of_extreme_points(const TriMesh& mesh, const glm::dvec3& direction, double fraction);

// Reads every part of the catalog from `dir` and computes the skeleton, segments, girths and blend
// lists. `log` gets one line per step.
TemplateSkeleton compute_template_skeleton(const std::string& dir,
                                           const std::function<void(const std::string&)>& log = {});

}  // namespace aiw
