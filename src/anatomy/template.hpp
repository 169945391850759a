// The full-body anatomy template as `aiw anatomy fit` reads it: template.json (written by
// `aiw_template joints`, see tools/template_tool.cpp) and the OBJ files it names, all in BodyParts3D
// 4.0 millimetres (Z up, the body's right at -X, anterior at -Y).
//
// template.json holds
//   - "joints": the template skeleton, named points (hip_r, knee_r, gh_r, sc_r, neck_base, head, ...)
//     placed from the bone meshes by template_joints.hpp, and "axes" (elbow, wrist, knee, ankle);
//   - "levels": the centre of each vertebral body (C1..L5) and of the sacrum's top (S1);
//   - "segments": the body's rigid pieces between two template joints (torso, neck, head, and per side
//     girdle, upper_arm, forearm, hand, thigh, shank, foot), each with the reference axis that fixes
//     its twist and its girth: the template's radius across the segment at a few stations along it;
//     "torso_t12" is the torso between T12 and T1, for rigs whose torso joints sit on those vertebrae;
//   - "parts": every bone and muscle group (template_catalog.hpp) with its OBJ file, its segment (the
//     one that carries it) and its blend list (the segments whose bones it touches; a muscle is
//     deformed by a blend of their maps, so one that spans a joint stays whole).
#pragma once
#include <array>
#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anatomy/segment_frame.hpp"
#include "anatomy/template_catalog.hpp"
#include "core/mesh.hpp"

namespace aiw {

// Half-axes of a segment's cross-section: +u (the reference direction), -u, +v, -v (v = axis x u).
constexpr int kHalfAxes = 4;

struct TemplateSegment {
  std::string name;                                  // "torso", "upper_arm_r", ...
  std::string from, to;                              // template joints at its two ends
  std::string reference = "anterior";                // "anterior" or "up": the axis that fixes the twist
  std::string family;                                // whose parts its girth is measured on (empty: its own)
  std::vector<double> stations;                      // t along from -> to where the girth was measured
  std::vector<std::array<double, kHalfAxes>> radii;  // mm, per station and half-axis (soft tissue included)
};

struct TemplatePart {
  std::string name, group, level, file;  // as in the catalog; file relative to the template folder
  PartKind kind = PartKind::Bone;
  char side = 'M';
  std::string segment;             // the segment that carries it
  std::vector<std::string> blend;  // segments it blends over (bones: just `segment`)
  TriMesh mesh;                    // loaded by load_template (mm)
};

struct TemplateSkeleton {
  std::string dir;  // the template folder
  std::map<std::string, glm::dvec3> joints;
  std::map<std::string, glm::dvec3> axes;
  std::map<std::string, glm::dvec3> levels;
  std::vector<TemplateSegment> segments;
  std::vector<TemplatePart> parts;

  const TemplateSegment* segment(const std::string& name) const;
  glm::dvec3 joint(const std::string& name) const;  // throws Error(Internal) for an unknown name
};

// Template frame directions (BodyParts3D).
inline const glm::dvec3 kTemplateUp{0, 0, 1}, kTemplateAnterior{0, -1, 0}, kTemplateRight{-1, 0, 0};

// The frame of a template segment (reference kTemplateAnterior or kTemplateUp, the other as fallback).
SegmentFrame template_segment_frame(const TemplateSkeleton& t, const TemplateSegment& s);

// The folder of the template shipped with aiw (data/anatomy/bodyparts3d_fullbody): AIW_TEMPLATE_DIR when
// set, else the source tree's copy.
std::string default_template_dir();

// template.json as JSON, and back. template_json writes numbers rounded to 0.01 mm.
nlohmann::json template_json(const TemplateSkeleton& t);
// Reads dir/template.json and every OBJ file it names. Throws Error(Input) naming the file for
// anything missing or malformed.
TemplateSkeleton load_template(const std::string& dir);

}  // namespace aiw
