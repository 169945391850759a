// Per-segment maps from the template into the character (docs/anatomy-fit.md, "Moving the parts").
//
// A segment's map takes a template point to its (along, u, v) coordinates in the template segment's
// frame, scales them and places them in the character segment's frame:
//   along: by L_character / L_template (the segment's length), so the joints land on the joints;
//   across (u, v): per half-axis (+u, -u, +v, -v) by the ratio of the character's girth to the
//   template's at that station (girth.hpp), interpolated between stations, clamped to [0.5, 2] times
//   the along scale and to [0.7, 1.4] times the half-axis' median over the segment (an arm's girth
//   measured where the ray runs into the chest is an outlier).
// Segment by segment:
//   torso      hip_mid (or t12) -> neck_base (or t1); girth scales, and at its ends the lateral scale
//              is the ratio of the hip joints' and the shoulder joints' spans where both sides exist
//   girdle_s   sc_s -> gh_s, with sc_s = the torso's map of the template's sc_s; u by the torso's
//              upper stations, v by the along scale
//   neck, upper_arm_s, forearm_s, thigh_s, shank_s: girth scales
//   head       one uniform scale, the median girth ratio of its middle stations (hair and hats do not
//              stretch the skull), clamped to [0.6, 2] times the torso's along scale
//   hand_s, foot_s: uniform, the along scale
// A segment without both of its ends in the character has no map: the parts it carries are dropped.
#pragma once
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anatomy/fit_landmarks.hpp"
#include "anatomy/template.hpp"
#include "core/grid.hpp"

namespace aiw {

struct SegmentMap {
  std::string name, from, to;  // the landmarks it runs between
  SegmentFrame tf, cf;         // template and character frames
  double along = 1.0;
  std::string mode;                                  // "girth" or "uniform"
  std::vector<double> t;                             // stations, increasing
  std::vector<std::array<double, kHalfAxes>> scale;  // per station and half-axis

  std::array<double, kHalfAxes> scale_at(double s) const;
  glm::dvec3 apply(const glm::dvec3& template_point) const;
  nlohmann::json to_json() const;
};
using SegmentMaps = std::map<std::string, SegmentMap>;

// `solid(voxel)`: the character's skin voxels (interior or boundary) on `grid`. Adds sc_r/sc_l to
// `landmarks` (from the torso's map).
SegmentMaps build_segment_maps(const TemplateSkeleton& t, Landmarks& landmarks, const glm::dvec3& up,
                               const glm::dvec3& anterior, const GridSpec& grid,
                               const std::function<bool(const glm::ivec3&)>& solid);

}  // namespace aiw
