#include "anatomy/template.hpp"
#include "anatomy/bodyparts3d_credit.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/obj_io.hpp"

namespace aiw {
namespace {

using json = nlohmann::json;

double round2(double v) { return std::round(v * 100.0) / 100.0; }
json vec(const glm::dvec3& v) { return json::array({round2(v.x), round2(v.y), round2(v.z)}); }
json unit(const glm::dvec3& v) {
  auto r = [](double x) { return std::round(x * 1e5) / 1e5; };
  return json::array({r(v.x), r(v.y), r(v.z)});
}

glm::dvec3 read_vec(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    fail(ErrorKind::Input, where + ": expected [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

const json& need(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) fail(ErrorKind::Input, where + ": missing \"" + key + "\"");
  return j[key];
}

std::map<std::string, glm::dvec3> read_points(const json& j, const std::string& where) {
  std::map<std::string, glm::dvec3> m;
  if (!j.is_object()) fail(ErrorKind::Input, where + ": expected an object of points");
  for (const auto& [k, v] : j.items()) m[k] = read_vec(v, where + "." + k);
  return m;
}

TemplateSegment read_segment(const json& s, const std::string& where) {
  TemplateSegment seg;
  seg.name = need(s, "name", where).get<std::string>();
  seg.from = need(s, "from", where).get<std::string>();
  seg.to = need(s, "to", where).get<std::string>();
  seg.reference = need(s, "reference", where).get<std::string>();
  seg.family = s.value("family", "");
  seg.stations = need(s, "stations", where).get<std::vector<double>>();
  for (const auto& r : need(s, "radii", where)) {
    const auto v = r.get<std::vector<double>>();
    if (v.size() != kHalfAxes) fail(ErrorKind::Input, where + ": each radii row has 4 numbers");
    seg.radii.push_back({v[0], v[1], v[2], v[3]});
  }
  if (seg.radii.size() != seg.stations.size() || seg.stations.empty())
    fail(ErrorKind::Input, where + ": one radii row per station, at least one station");
  return seg;
}

TemplatePart read_part(const json& p, const std::string& where) {
  TemplatePart part;
  part.name = need(p, "name", where).get<std::string>();
  part.group = need(p, "group", where).get<std::string>();
  part.level = p.value("level", "");
  part.file = need(p, "file", where).get<std::string>();
  const std::string kind = need(p, "kind", where).get<std::string>();
  if (kind != "bone" && kind != "muscle") fail(ErrorKind::Input, where + ": kind is \"bone\" or \"muscle\"");
  part.kind = kind == "bone" ? PartKind::Bone : PartKind::Muscle;
  const std::string side = need(p, "side", where).get<std::string>();
  part.side = side.empty() ? 'M' : side[0];
  part.segment = need(p, "segment", where).get<std::string>();
  part.blend = need(p, "blend", where).get<std::vector<std::string>>();
  return part;
}

}  // namespace

const TemplateSegment* TemplateSkeleton::segment(const std::string& name) const {
  for (const auto& s : segments)
    if (s.name == name) return &s;
  return nullptr;
}

glm::dvec3 TemplateSkeleton::joint(const std::string& name) const {
  const auto it = joints.find(name);
  if (it == joints.end()) fail(ErrorKind::Internal, "template: no joint '" + name + "'");
  return it->second;
}

SegmentFrame template_segment_frame(const TemplateSkeleton& t, const TemplateSegment& s) {
  const bool up = s.reference == "up";
  return segment_frame(t.joint(s.from), t.joint(s.to), up ? kTemplateUp : kTemplateAnterior,
                       up ? kTemplateAnterior : kTemplateUp);
}

std::string default_template_dir() {
  if (const char* env = std::getenv("AIW_TEMPLATE_DIR"); env && *env) return env;
  return std::string(AIW_SOURCE_DIR) + "/data/anatomy/bodyparts3d_fullbody";
}

json template_json(const TemplateSkeleton& t) {
  json j;
  j["aiw_template"] = 1;
  j["description"] =
      "BodyParts3D 4.0 full-body template for `aiw anatomy fit`: millimetres, Z up, the body's right at -X, "
      "anterior at -Y. Written by `aiw_template joints` (tools/template_tool.cpp); see README.md here.";
  j["credit"] = kBodyParts3DCredit;
  for (const auto& [k, v] : t.joints) j["joints"][k] = vec(v);
  for (const auto& [k, v] : t.axes) j["axes"][k] = unit(v);
  for (const auto& [k, v] : t.levels) j["levels"][k] = vec(v);
  j["segments"] = json::array();
  for (const auto& s : t.segments) {
    json r = json::array();
    for (const auto& row : s.radii) r.push_back({round2(row[0]), round2(row[1]), round2(row[2]), round2(row[3])});
    json e = {{"name", s.name},           {"from", s.from},         {"to", s.to},
              {"reference", s.reference}, {"stations", s.stations}, {"radii", r}};
    if (!s.family.empty()) e["family"] = s.family;
    j["segments"].push_back(e);
  }
  j["parts"] = json::array();
  for (const auto& p : t.parts) {
    json e = {{"name", p.name},
              {"kind", p.kind == PartKind::Bone ? "bone" : "muscle"},
              {"side", std::string(1, p.side)},
              {"group", p.group},
              {"file", p.file},
              {"segment", p.segment},
              {"blend", p.blend}};
    if (!p.level.empty()) e["level"] = p.level;
    j["parts"].push_back(e);
  }
  return j;
}

TemplateSkeleton load_template(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string path = (fs::path(dir) / "template.json").string();
  std::ifstream in(path);
  if (!in) fail(ErrorKind::Input, path + ": cannot read the anatomy template; set AIW_TEMPLATE_DIR or pass --template");
  json j;
  try {
    j = json::parse(in);
  } catch (const std::exception& e) {
    fail(ErrorKind::Input, path + ": not valid JSON: " + e.what());
  }
  TemplateSkeleton t;
  t.dir = dir;
  try {
    if (need(j, "aiw_template", path) != 1) fail(ErrorKind::Input, path + ": unsupported aiw_template version");
    t.joints = read_points(need(j, "joints", path), path + ": joints");
    t.axes = read_points(need(j, "axes", path), path + ": axes");
    t.levels = read_points(need(j, "levels", path), path + ": levels");
    for (const auto& s : need(j, "segments", path)) t.segments.push_back(read_segment(s, path + ": segments"));
    for (const auto& p : need(j, "parts", path)) t.parts.push_back(read_part(p, path + ": parts"));
  } catch (const json::exception& e) {
    fail(ErrorKind::Input, path + ": " + e.what());
  }
  for (auto& p : t.parts) {
    p.mesh = load_obj((fs::path(dir) / p.file).string());
    if (!t.segment(p.segment))
      fail(ErrorKind::Input, path + ": part '" + p.name + "' names unknown segment '" + p.segment + "'");
  }
  return t;
}

}  // namespace aiw
