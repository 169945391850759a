#include "anatomy/fit.hpp"
#include "anatomy/bodyparts3d_credit.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <unordered_map>

#include "anatomy/fit_assign.hpp"
#include "anatomy/fit_character.hpp"
#include "anatomy/fit_shrink.hpp"
#include "anatomy/template.hpp"
#include "anatomy/template_catalog.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "cpu/voxelize.hpp"
#include "io/beta_presets.hpp"
#include "io/obj_io.hpp"

namespace aiw {
namespace {

using json = nlohmann::json;

// Vertices with identical positions merged, as the bind welds them before voxelizing.
TriMesh weld_exact(const TriMesh& m) {
  TriMesh out;
  std::map<std::array<uint32_t, 3>, uint32_t> index;
  std::vector<uint32_t> remap(m.positions.size());
  for (size_t v = 0; v < m.positions.size(); ++v) {
    std::array<uint32_t, 3> key;
    for (int k = 0; k < 3; ++k) {
      float f = m.positions[v][k];
      if (f == 0.0f) f = 0.0f;
      std::memcpy(&key[size_t(k)], &f, 4);
    }
    const auto [it, fresh] = index.emplace(key, uint32_t(out.positions.size()));
    if (fresh) out.positions.push_back(m.positions[v]);
    remap[v] = it->second;
  }
  for (const auto& t : m.triangles) out.triangles.push_back({remap[t.x], remap[t.y], remap[t.z]});
  return out;
}

json vec_json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

json joints_report(const TemplateSkeleton& t, const Landmarks& L) {
  json out = json::array();
  for (const auto& [name, p] : t.joints) {
    const auto it = L.find(name);
    if (it == L.end())
      out.push_back({{"template_joint", name}, {"matched", false}, {"source", "not matched"}});
    else
      out.push_back({{"template_joint", name},
                     {"matched", true},
                     {"source", it->second.source},
                     {"position", vec_json(it->second.p)}});
  }
  return out;
}

json rig_report(const Skin& skin, const Humanoid& h) {
  json roles = json::object();
  for (const auto& [role, js] : h.roles) {
    json names = json::array();
    for (int j : js) names.push_back(skin.joints[size_t(j)].name);
    roles[role] = names;
  }
  json extras = json::array();
  for (int j : h.extras) extras.push_back(skin.joints[size_t(j)].name);
  return {{"method", h.method},         {"front_from", h.facing},
          {"up", vec_json(h.up)},       {"anterior", vec_json(h.anterior)},
          {"right", vec_json(h.right)}, {"roles", roles},
          {"extras_keep_gvb", extras},  {"notes", h.notes}};
}

// Explicit beta values from the full-body preset, by each bone's preset name; every muscle is named at
// least once, so the manifest loader has nothing to warn about.
json beta_values(const std::vector<FittedBone>& bones, const std::vector<std::string>& muscles) {
  const BetaPreset* p = find_beta_preset("full-body");
  auto index = [](const std::vector<std::string>& names, const std::string& n) {
    for (size_t i = 0; i < names.size(); ++i)
      if (anatomy_name_key(names[i]) == anatomy_name_key(n)) return int(i);
    return -1;
  };
  json values = json::object();
  std::vector<bool> named(muscles.size(), false);
  for (const auto& b : bones) {
    const int col = index(p->bones, b.beta_name);
    for (size_t m = 0; m < muscles.size() && col >= 0; ++m) {
      const int row = index(p->muscles, muscles[m]);
      if (row >= 0 && p->beta[size_t(col)][size_t(row)] != 0)
        values[b.name][muscles[m]] = p->beta[size_t(col)][size_t(row)], named[m] = true;
    }
  }
  for (size_t m = 0; m < muscles.size() && !bones.empty(); ++m)
    if (!named[m]) values[bones[0].name][muscles[m]] = 0;
  return values;
}

int obj_decimals(const TriMesh& skin) {
  const double extent = glm::length(skin.bbox_max() - skin.bbox_min());
  return std::clamp(int(std::ceil(6.0 - std::log10(std::max(extent, 1e-12)))), 3, 12);
}

// The manifest and its mesh files: one bone entry per driven joint, one muscle entry per kept muscle.
void assemble(FitResult& r, const std::vector<FittedPart>& parts, const std::vector<FittedBone>& bones,
              const Skin& skin, const std::string& input) {
  const std::string header = std::string(kBodyParts3DCredit) + "\nFitted into " + input +
                             " by `aiw anatomy fit` (derived from BodyParts3D 4.0, CC BY-SA 2.1 JP).\n"
                             "Units and frame: the skin's bind space.";
  json jb = json::array(), jm = json::array();
  for (const auto& b : bones) {
    FitMesh f{"bones/" + snake_case(b.name) + ".obj", {}, true, header};
    f.mesh = b.mesh;
    std::string from;
    for (const auto& n : b.parts) from += (from.empty() ? "" : ", ") + n;
    f.header += "\nBone '" + b.name + "' driving joint " + skin.joints[size_t(b.joint)].name + ": " + from;
    jb.push_back({{"name", b.name},
                  {"joint", skin.joints[size_t(b.joint)].name},
                  {"skin", r.skin},
                  {"meshes", {f.path}},
                  {"_parts", from}});
    r.meshes.push_back(std::move(f));
  }
  std::vector<std::string> muscles;
  for (const auto& p : parts) {
    if (p.part->kind != PartKind::Muscle || !p.dropped.empty()) continue;
    FitMesh f{"muscles/" + snake_case(p.part->name) + ".obj", p.mesh, false,
              header + "\nMuscle group '" + p.part->name + "'"};
    jm.push_back({{"name", p.part->name}, {"meshes", {f.path}}});
    muscles.push_back(p.part->name);
    r.meshes.push_back(std::move(f));
  }
  r.manifest = {{"aiw_anatomy", 1},
                {"description", "BodyParts3D full-body template fitted into " + input + " by aiw anatomy fit"},
                {"_credit", kBodyParts3DCredit},
                {"units", "m"},
                {"skin_units", "m"},
                {"_units", "the meshes are already in the skin's bind frame and units; no transform"},
                {"bones", jb},
                {"muscles", jm},
                {"beta",
                 {{"_note", "the full-body preset's values (docs/anatomy-manifest.md), by each bone's group"},
                  {"values", beta_values(bones, muscles)}}}};
}

// Totals of the inside-skin figures over the kept parts.
json inside_totals(const json& per_part, const std::vector<FittedPart>& parts) {
  size_t bv = 0, bi = 0, bg = 0, mv = 0, mi = 0, mg = 0;
  for (const auto& e : per_part) {
    if (!e["kept"].get<bool>()) continue;
    const bool bone = std::any_of(parts.begin(), parts.end(), [&](const FittedPart& p) {
      return p.part->name == e["part"].get<std::string>() && p.part->kind == PartKind::Bone;
    });
    (bone ? bv : mv) += e["voxels"].get<size_t>();
    (bone ? bi : mi) += e["inside_skin"].get<size_t>();
    (bone ? bg : mg) += e["with_gap"].get<size_t>();
  }
  auto share = [](size_t a, size_t b) { return b ? double(a) / double(b) : 1.0; };
  return {{"bone_voxels", bv},
          {"bone_voxels_inside_skin", bi},
          {"bone_voxels_with_gap", bg},
          {"muscle_voxels", mv},
          {"muscle_voxels_inside_skin", mi},
          {"muscle_voxels_with_gap", mg},
          {"bone_share_inside", share(bi, bv)},
          {"bone_share_with_gap", share(bg, bv)},
          {"muscle_share_inside", share(mi, mv)},
          {"muscle_share_with_gap", share(mg, mv)}};
}

json parts_report(const std::vector<FittedPart>& parts, const std::vector<FittedBone>& bones, const Skin& skin) {
  json out = json::array();
  for (size_t i = 0; i < parts.size(); ++i) {
    const FittedPart& p = parts[i];
    json e = {
        {"part", p.part->name}, {"kind", p.part->kind == PartKind::Bone ? "bone" : "muscle"}, {"segments", p.segments}};
    if (!p.dropped.empty()) e["dropped"] = p.dropped;
    for (const auto& b : bones)
      if (std::find(b.parts.begin(), b.parts.end(), p.part->name) != b.parts.end())
        e["bones"].push_back(b.name), e["joints"].push_back(skin.joints[size_t(b.joint)].name);
    out.push_back(e);
  }
  return out;
}

}  // namespace

FitResult fit_anatomy(const GltfDocument& doc, const FitOptions& opt, Progress& progress) {
  FitResult r;
  progress.stage("anatomy fit: read the template");
  const TemplateSkeleton t = load_template(opt.template_dir.empty() ? default_template_dir() : opt.template_dir);
  progress.end();
  progress.stage("anatomy fit: which joint is which");
  const Character c = character_of(doc);
  const Skin& skin = doc.skins[size_t(c.skin)];
  r.skin = c.skin, r.skins = c.skins, r.warnings = c.warnings, r.skin_mesh = c.mesh;
  const Humanoid h = analyse_humanoid(skin, c.pose.position, c.mesh.positions, opt.rig);
  r.up = h.up, r.anterior = h.anterior;
  progress.end();
  progress.stage("anatomy fit: voxelize the skin");
  const GridSpec grid = character_grid(c, opt.resolution);
  const std::vector<VoxelClass> cls = voxelize_skin(grid, weld_exact(c.mesh));
  const FitField field = make_fit_field(grid, cls, 1, opt.threads);
  progress.end();
  progress.stage("anatomy fit: segment maps and girth");
  Landmarks L = character_landmarks(t, skin, h, c.pose.position, c.mesh.positions);
  const auto solid = [&](const glm::ivec3& v) {
    return field.cls[size_t(grid.index(v.x, v.y, v.z))] != VoxelClass::Exterior;
  };
  const SegmentMaps maps = build_segment_maps(t, L, h.up, h.anterior, grid, solid);
  progress.end();
  progress.stage("anatomy fit: move " + std::to_string(t.parts.size()) + " parts");
  std::vector<FittedPart> parts = deform_parts(t, maps);
  progress.end();
  progress.stage("anatomy fit: press inside the skin");
  const json inside = shrink_to_fit(field, parts);
  progress.end();
  std::vector<std::string> notes = h.notes;
  const std::vector<FittedBone> bones = assign_bones(t, maps, h, skin, c.pose.position, parts, notes);
  if (bones.empty())
    fail(ErrorKind::Bind, doc.path + ": the anatomy fit placed no bone inside the skin; bind without --anatomy (GVB)");
  assemble(r, parts, bones, skin, doc.path);
  json seg = json::object();
  for (const auto& [name, m] : maps) seg[name] = m.to_json();
  json missing = json::array();
  for (const auto& s : t.segments)
    if (s.family.empty() && !maps.count(s.name)) missing.push_back(s.name);
  const json totals = inside_totals(inside, parts);
  r.report = {{"aiw_fit_report", 1},
              {"input", doc.path},
              {"template", t.dir},
              {"resolution", opt.resolution},
              {"grid", {{"dims", {grid.dims.x, grid.dims.y, grid.dims.z}}, {"voxel_width", grid.width}}},
              {"skin", c.skin},
              {"skins", c.skins},
              {"rig", rig_report(skin, h)},
              {"template_joints", joints_report(t, L)},
              {"segments", seg},
              {"segments_without_joints", missing},
              {"parts", parts_report(parts, bones, skin)},
              {"inside_skin", inside},
              {"inside_totals", totals},
              {"notes", notes}};
  size_t kept = 0;
  for (const auto& p : parts) kept += p.dropped.empty();
  char line[320];
  std::snprintf(line, sizeof line,
                "%zu of %zu template parts kept (%zu bones on %zu joints, %zu muscles); bone voxels inside the skin "
                "with a one-voxel gap %.1f%%, muscle voxels %.2f%%",
                kept, parts.size(), bones.size(), bones.size(), r.manifest["muscles"].size(),
                100 * totals["bone_share_with_gap"].get<double>(), 100 * totals["muscle_share_with_gap"].get<double>());
  r.summary = line;
  return r;
}

void write_fit(const FitResult& fit, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "bones", ec);
  fs::create_directories(fs::path(dir) / "muscles", ec);
  if (ec) fail(ErrorKind::Output, "cannot create " + dir + ": " + ec.message());
  int decimals = 6;
  TriMesh all;
  for (const auto& m : fit.meshes) all.append(m.mesh);
  decimals = obj_decimals(all);
  for (const auto& m : fit.meshes) save_obj(m.mesh, (fs::path(dir) / m.path).string(), m.header, decimals);
  write_file_atomically((fs::path(dir) / "fit_report.json").string(), fit.report.dump(1) + "\n");
  write_file_atomically((fs::path(dir) / "anatomy.json").string(), fit.manifest.dump(1) + "\n");
}

}  // namespace aiw
