// Moving the template's parts into the character (docs/anatomy-fit.md, "Moving the parts").
//
// A bone goes with its segment's map alone, so it keeps its shape (up to the segment's scales). A
// muscle vertex p is moved by a blend of the maps of the segments in the muscle's blend list that the
// character has:  p' = sum_s w_s(p) map_s(p),  w_s = 1 / (d_s(p)^2 + (10 mm)^2)^2, normalised, where
// d_s(p) is the template distance from p to the nearest bone that segment s carries. So a muscle that
// spans a joint (the deltoid from the girdle to the humerus, the gastrocnemius from the femur to the
// shank) stays whole and follows both bones, like skin under linear blend skinning.
#pragma once
#include <string>
#include <vector>

#include "anatomy/fit_segments.hpp"
#include "anatomy/template.hpp"

namespace aiw {

struct FittedPart {
  const TemplatePart* part = nullptr;
  TriMesh mesh;                       // in the character's bind space (empty when dropped)
  std::vector<std::string> segments;  // the segments that moved it
  std::string dropped;                // why it was left out ("" = kept)
};

// One entry per template part, in the template's order. A part whose own segment has no map is
// dropped ("no joints for <segment>"); a muscle keeps the available segments of its blend list.
std::vector<FittedPart> deform_parts(const TemplateSkeleton& t, const SegmentMaps& maps);

}  // namespace aiw
