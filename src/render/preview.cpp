#include "render/preview.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "core/error.hpp"
#include "cpu/lbs.hpp"
#include "gpu/lbs_gpu.hpp"
#include "render/colormap.hpp"
#include "render/font.hpp"
#include "render/offscreen.hpp"
#include "rig/posing.hpp"

namespace aiw {

PreviewColor parse_preview_color(const std::string& name) {
  if (name == "shaded") return PreviewColor::Shaded;
  if (name == "dominant") return PreviewColor::Dominant;
  if (name == "bone") return PreviewColor::Bone;
  fail(ErrorKind::Usage, "unknown --color '" + name + "': use shaded, dominant or bone (with --bone NAME)");
}

WeightSet original_weight_set(const GltfDocument& doc, const std::string& label) {
  WeightSet s;
  s.label = label;
  for (const auto& p : doc.primitives) {
    if (p.original_influences == 0)
      fail(ErrorKind::Input, doc.path + ": mesh " + std::to_string(p.mesh) + " primitive " +
                                 std::to_string(p.primitive) +
                                 " has no weights (JOINTS_0/WEIGHTS_0) to show; bind it first (aiw bind)");
    PrimitiveInfluences inf;
    inf.k = p.original_influences;
    inf.joints = p.original_joints;
    inf.weights = p.original_weights;
    s.influences.push_back(std::move(inf));
  }
  return s;
}

namespace {

const Rgb kInk{30, 30, 30};
const Rgb kPaper{255, 255, 255};
const glm::vec3 kShadedColor{0.72f, 0.76f, 0.84f};
const glm::vec3 kNoWeightColor{0.55f, 0.55f, 0.55f};

// Every skinned primitive in one mesh; joints index the concatenation of every skin's joint list.
struct MergedMesh {
  std::vector<glm::vec3> rest, normals;
  std::vector<glm::uvec3> triangles;
  std::vector<int> joint_node;    // merged joint -> glTF node
  std::vector<int> joint_legend;  // merged joint -> legend index (one per distinct node, skeleton order)
  std::vector<std::string> legend_names;
  std::vector<size_t> skin_base;  // first merged joint of each skin
};

std::vector<glm::vec3> file_normals(const GltfDocument& doc, const SkinnedPrimitive& p) {
  const auto& prim = doc.model.meshes[p.mesh].primitives[p.primitive];
  const auto it = prim.attributes.find("NORMAL");
  if (it != prim.attributes.end()) {
    try {
      int comps = 0;
      const auto v = read_accessor_values(doc.model, it->second, "NORMAL", comps);
      if (comps == 3 && v.size() == 3 * p.positions.size()) {
        std::vector<glm::vec3> n(p.positions.size());
        bool finite = true;
        for (size_t i = 0; i < n.size(); ++i) {
          n[i] = glm::vec3(float(v[3 * i]), float(v[3 * i + 1]), float(v[3 * i + 2]));
          finite = finite && std::isfinite(n[i].x) && std::isfinite(n[i].y) && std::isfinite(n[i].z);
        }
        if (finite) return n;
      }
    } catch (const Error&) {
      // a broken NORMAL accessor: fall back to normals from the triangles
    }
  }
  return vertex_normals(p.positions, p.triangles);
}

MergedMesh merge(const GltfDocument& doc) {
  MergedMesh m;
  std::map<int, int> legend_of_node;
  for (const auto& s : doc.skins) {
    m.skin_base.push_back(m.joint_node.size());
    for (const auto& j : s.joints) {
      m.joint_node.push_back(j.node);
      auto [it, fresh] = legend_of_node.emplace(j.node, int(m.legend_names.size()));
      if (fresh) m.legend_names.push_back(j.name);
      m.joint_legend.push_back(it->second);
    }
  }
  for (const auto& p : doc.primitives) {
    const uint32_t base = uint32_t(m.rest.size());
    m.rest.insert(m.rest.end(), p.positions.begin(), p.positions.end());
    const auto n = file_normals(doc, p);
    m.normals.insert(m.normals.end(), n.begin(), n.end());
    for (const auto& t : p.triangles) m.triangles.push_back(t + glm::uvec3(base));
  }
  return m;
}

struct SetArrays {
  std::vector<std::array<uint16_t, kMaxInfluences>> joints;  // merged joint indices
  std::vector<std::array<float, kMaxInfluences>> weights;
};

SetArrays merge_set(const GltfDocument& doc, const MergedMesh& m, const WeightSet& set) {
  if (set.influences.size() != doc.primitives.size())
    fail(ErrorKind::Input, "weight set '" + set.label + "' has " + std::to_string(set.influences.size()) +
                               " primitives, " + doc.path + " has " + std::to_string(doc.primitives.size()));
  SetArrays a;
  for (size_t i = 0; i < doc.primitives.size(); ++i) {
    const auto& p = doc.primitives[i];
    const auto& inf = set.influences[i];
    if (inf.joints.size() != p.positions.size() || inf.weights.size() != p.positions.size())
      fail(ErrorKind::Input, "weight set '" + set.label + "': mesh " + std::to_string(p.mesh) + " has " +
                                 std::to_string(p.positions.size()) + " vertices but " +
                                 std::to_string(inf.weights.size()) + " weight rows");
    const size_t base = m.skin_base[p.skin];
    const size_t count = doc.skins[p.skin].joints.size();
    for (size_t v = 0; v < p.positions.size(); ++v) {
      std::array<uint16_t, kMaxInfluences> j{};
      std::array<float, kMaxInfluences> w{};
      for (int k = 0; k < kMaxInfluences; ++k) {
        if (inf.weights[v][k] == 0.0f) continue;
        if (inf.joints[v][k] >= count)
          fail(ErrorKind::Input, "weight set '" + set.label + "': mesh " + std::to_string(p.mesh) + " vertex " +
                                     std::to_string(v) + " names joint " + std::to_string(inf.joints[v][k]) +
                                     " but its skin has " + std::to_string(count));
        j[k] = uint16_t(base + inf.joints[v][k]);
        w[k] = inf.weights[v][k];
      }
      a.joints.push_back(j);
      a.weights.push_back(w);
    }
  }
  return a;
}

// Largest-weight merged joint of each vertex (weights of a repeated joint summed), -1 without weight.
std::vector<int> dominant_joints(const SetArrays& a, const MergedMesh& m) {
  std::vector<int> out(a.joints.size(), -1);
  for (size_t v = 0; v < a.joints.size(); ++v) {
    std::map<int, float> sum;
    for (int k = 0; k < kMaxInfluences; ++k)
      if (a.weights[v][k] > 0) sum[m.joint_legend[a.joints[v][k]]] += a.weights[v][k];
    float best = 0;
    for (const auto& [legend, w] : sum)
      if (w > best) best = w, out[v] = legend;
  }
  return out;
}

std::vector<int> bone_legend_indices(const GltfDocument& doc, const MergedMesh& m, const std::string& bone) {
  std::vector<int> hits;
  for (size_t i = 0; i < m.legend_names.size(); ++i)
    if (m.legend_names[i] == bone) hits.push_back(int(i));
  if (hits.empty()) {
    std::string names;
    for (const auto& n : m.legend_names) names += (names.empty() ? "" : ", ") + n;
    fail(ErrorKind::Usage, doc.path + " has no joint named '" + bone + "'; its joints: " + names);
  }
  return hits;
}

struct Frame {
  std::string label;
  std::vector<glm::dmat4> skin;  // merged skin matrices
};

std::vector<Frame> make_frames(const GltfDocument& doc, const PreviewOptions& o, const MergedMesh& m) {
  std::vector<std::pair<std::string, std::vector<NodePose>>> poses;
  char buf[64];
  if (o.frames > 0) {
    if (doc.model.animations.empty())
      fail(ErrorKind::Usage, doc.path + " has no animation to take --frames from; use --pose FILE or the rest pose");
    const int anim = find_animation(doc, o.animation.empty() ? "0" : o.animation);
    const auto [t0, t1] = animation_range(doc, anim);
    for (int f = 0; f < o.frames; ++f) {
      const double t = o.frames == 1 ? t0 : t0 + (t1 - t0) * double(f) / double(o.frames - 1);
      auto pose = rest_pose(doc);
      apply_animation(doc, anim, t, pose);
      std::snprintf(buf, sizeof buf, "t=%.2fs", t);
      poses.emplace_back(buf, std::move(pose));
    }
  } else {
    auto pose = rest_pose(doc);
    std::string label = "rest pose";
    if (!o.animation.empty()) {
      const int anim = find_animation(doc, o.animation);
      apply_animation(doc, anim, o.time, pose);
      const std::string& name = doc.model.animations[anim].name;
      std::snprintf(buf, sizeof buf, " t=%.2fs", o.time);
      label = (name.empty() ? "animation " + std::to_string(anim) : name) + buf;
    }
    poses.emplace_back(label, std::move(pose));
  }
  if (!o.pose_file.empty())
    for (auto& [label, pose] : poses) {
      apply_pose_file(doc, o.pose_file, pose);
      label = (o.frames > 0 || !o.animation.empty() ? label + " + " : "") +
              std::filesystem::path(o.pose_file).filename().string();
    }
  std::vector<Frame> frames;
  for (const auto& [label, pose] : poses) {
    const auto world = pose_world_matrices(doc, pose);
    Frame f;
    f.label = label;
    for (size_t s = 0; s < doc.skins.size(); ++s) {
      const auto mats = skin_matrices(doc, int(s), world);
      f.skin.insert(f.skin.end(), mats.begin(), mats.end());
    }
    if (f.skin.size() != m.joint_node.size()) fail(ErrorKind::Internal, "preview: skin matrix count");
    frames.push_back(std::move(f));
  }
  return frames;
}

std::string fit_text(const std::string& s, int width, int scale) {
  const int chars = std::max(1, (width + scale) / (kGlyphAdvance * scale));
  if (int(s.size()) <= chars) return s;
  return chars > 2 ? s.substr(0, size_t(chars - 2)) + ".." : s.substr(0, size_t(chars));
}

const char* color_name(PreviewColor c) {
  switch (c) {
    case PreviewColor::Shaded: return "shaded";
    case PreviewColor::Dominant: return "dominant bone";
    default: return "bone weight";
  }
}

void check_preview_options(const GltfDocument& doc, const std::vector<WeightSet>& sets, const PreviewOptions& o) {
  if (sets.empty()) fail(ErrorKind::Internal, "render_sheet: no weight set");
  if (o.views.empty()) fail(ErrorKind::Usage, "no view to render: use --view front|back|side|all");
  if (o.width < 16 || o.height < 16 || o.width > 4096 || o.height > 4096)
    fail(ErrorKind::Usage, "tile size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                               " is out of range: use --size WxH with sides 16..4096");
  if (o.frames < 0 || o.frames > 64) fail(ErrorKind::Usage, "--frames must be 1..64");
  if (o.color == PreviewColor::Bone && o.bone.empty())
    fail(ErrorKind::Usage, "--color bone needs --bone NAME (a joint of " + doc.path + ")");
  if (doc.primitives.empty()) fail(ErrorKind::Input, doc.path + " has no skinned mesh to show");
}

// Per weight set its merged arrays and vertex colours (on the device), and the legend entries they use.
struct SetColors {
  std::vector<SetArrays> arrays;
  std::vector<Buffer> colors;
  std::set<int> used_legend;
};
SetColors set_colors(VulkanContext& ctx, const GltfDocument& doc, const MergedMesh& mesh,
                     const std::vector<WeightSet>& sets, const PreviewOptions& o, const std::vector<int>& bone_hits) {
  SetColors out;
  for (const WeightSet& s : sets) {
    out.arrays.push_back(merge_set(doc, mesh, s));
    std::vector<glm::vec3> c(mesh.rest.size(), kShadedColor);
    if (o.color == PreviewColor::Dominant) {
      const auto dom = dominant_joints(out.arrays.back(), mesh);
      for (size_t v = 0; v < c.size(); ++v) {
        c[v] = dom[v] < 0 ? kNoWeightColor : bone_color(dom[v]);
        if (dom[v] >= 0) out.used_legend.insert(dom[v]);
      }
    } else if (o.color == PreviewColor::Bone) {
      const auto& a = out.arrays.back();
      for (size_t v = 0; v < c.size(); ++v) {
        float w = 0;
        for (int k = 0; k < kMaxInfluences; ++k)
          if (a.weights[v][k] > 0 && std::count(bone_hits.begin(), bone_hits.end(), mesh.joint_legend[a.joints[v][k]]))
            w += a.weights[v][k];
        c[v] = heat_color(w);
      }
    }
    out.colors.push_back(upload_colors(ctx, c));
  }
  return out;
}

// Where everything goes on the sheet: one row per view, one column per (frame, set); a single column is
// laid out as a row instead. The legend is right of the tiles.
struct SheetLayout {
  int scale, line, pad, columns, rows, tile_w, tile_h, header, swatch, grid_h;
  bool transpose;
  std::string title;
  std::vector<int> entries;  // legend entries, for the dominant colours
  int legend_w = 0, legend_rows = 0, legend_cols = 0, legend_col_w = 0;
  int sheet_w = 0, sheet_h = 0;
};
SheetLayout sheet_layout(const GltfDocument& doc, const PreviewOptions& o, const MergedMesh& mesh, size_t frames,
                         size_t sets, const std::set<int>& used_legend) {
  SheetLayout L;
  L.scale = o.width >= 360 ? 2 : 1;
  const int scale = L.scale;
  L.line = (kGlyphLine + 3) * scale;
  L.pad = 6 * scale;
  const int cells = int(frames * sets), nviews = int(o.views.size());
  L.transpose = cells == 1;
  L.columns = L.transpose ? nviews : cells, L.rows = L.transpose ? 1 : nviews;
  L.tile_w = o.width, L.tile_h = o.height + L.line;
  L.title = !o.title.empty() ? o.title
                             : std::filesystem::path(doc.path).filename().string() + " - " + color_name(o.color) +
                                   (o.color == PreviewColor::Bone ? ": " + o.bone : std::string());
  L.header = L.line + L.pad;
  L.entries.assign(used_legend.begin(), used_legend.end());
  L.swatch = 8 * scale;
  L.grid_h = L.rows * L.tile_h + (L.rows - 1) * L.pad;
  if (o.color == PreviewColor::Dominant && !L.entries.empty()) {
    for (int e : L.entries)
      L.legend_col_w = std::max(L.legend_col_w, L.swatch + 4 * scale + text_width(mesh.legend_names[e], scale));
    L.legend_col_w += L.pad;
    L.legend_rows = std::max(1, L.grid_h / L.line);
    L.legend_cols = (int(L.entries.size()) + L.legend_rows - 1) / L.legend_rows;
    L.legend_rows = (int(L.entries.size()) + L.legend_cols - 1) / L.legend_cols;
    L.legend_w = L.legend_cols * L.legend_col_w + L.pad;
  } else if (o.color == PreviewColor::Bone) {
    L.legend_w = std::max(text_width("weight", scale), 16 * scale + 4 * scale + text_width("0.5", scale)) + 2 * L.pad;
  }
  L.sheet_w = std::max(L.pad + L.columns * L.tile_w + (L.columns - 1) * L.pad + L.pad + L.legend_w,
                       text_width(L.title, scale) + 2 * L.pad);
  L.sheet_h = L.header + std::max(L.grid_h, L.legend_rows * L.line) + L.pad;
  return L;
}

void draw_legend(Image& sheet, const SheetLayout& L, const PreviewOptions& o, const MergedMesh& mesh) {
  const int scale = L.scale;
  const int lx = L.pad + L.columns * L.tile_w + (L.columns - 1) * L.pad + L.pad;
  if (o.color == PreviewColor::Dominant) {
    for (size_t i = 0; i < L.entries.size(); ++i) {
      const int col = int(i) / std::max(L.legend_rows, 1), row = int(i) % std::max(L.legend_rows, 1);
      const int x = lx + col * L.legend_col_w, y = L.header + row * L.line;
      fill_rect(sheet, x, y, L.swatch, L.swatch, to_rgb(bone_color(L.entries[i])));
      draw_text(sheet, x + L.swatch + 4 * scale, y + (L.swatch - text_height(scale)) / 2,
                mesh.legend_names[L.entries[i]], kInk, scale);
    }
  } else if (o.color == PreviewColor::Bone) {
    const int bar_h = std::max(32, std::min(L.grid_h - 3 * L.line, 200 * scale));
    const int y0 = L.header + L.line;
    draw_text(sheet, lx, L.header, "weight", kInk, scale);
    for (int y = 0; y < bar_h; ++y)
      fill_rect(sheet, lx, y0 + y, 16 * scale, 1, to_rgb(heat_color(1.0f - float(y) / float(bar_h - 1))));
    const int tx = lx + 16 * scale + 4 * scale;
    draw_text(sheet, tx, y0, "1", kInk, scale);
    draw_text(sheet, tx, y0 + bar_h / 2 - text_height(scale) / 2, "0.5", kInk, scale);
    draw_text(sheet, tx, y0 + bar_h - text_height(scale), "0", kInk, scale);
  }
}

}  // namespace

Image render_sheet_image(const GltfDocument& doc, const std::vector<WeightSet>& sets, const PreviewOptions& o) {
  check_preview_options(doc, sets, o);
  const int ss = std::clamp(o.supersample, 1, 4);
  const MergedMesh mesh = merge(doc);
  std::vector<int> bone_hits;
  if (o.color == PreviewColor::Bone) bone_hits = bone_legend_indices(doc, mesh, o.bone);
  const std::vector<Frame> frames = make_frames(doc, o, mesh);

  std::unique_ptr<VulkanContext> own;
  VulkanContext* ctx = o.context;
  if (!ctx) {
    own = std::make_unique<VulkanContext>(o.device);
    ctx = own.get();
  }
  const SetColors sc = set_colors(*ctx, doc, mesh, sets, o, bone_hits);
  const Buffer indices = upload_indices(*ctx, mesh.triangles);

  // Skin every (frame, set) on the GPU; the union of the posed boxes frames every view.
  std::vector<LbsGpuBuffers> skinned;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const Frame& f : frames)
    for (const SetArrays& a : sc.arrays) {
      skinned.push_back(skin_positions_normals_gpu_buffers(*ctx, mesh.rest, mesh.normals, a.joints, a.weights, f.skin));
      for (const auto& p : download_skinned(skinned.back(), false).positions)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
  if (!(lo.x <= hi.x)) fail(ErrorKind::Input, doc.path + ": the posed mesh has no finite vertex");

  const SheetLayout L = sheet_layout(doc, o, mesh, frames.size(), sets.size(), sc.used_legend);
  Image sheet(L.sheet_w, L.sheet_h, kPaper);
  draw_text(sheet, L.pad, L.pad, L.title, kInk, L.scale);
  OffscreenRenderer renderer(*ctx, o.width * ss, o.height * ss);
  Shading shading;
  if (o.color != PreviewColor::Shaded) shading.ambient = 0.55f, shading.diffuse = 0.5f;  // keep colours readable
  for (int r = 0; r < int(o.views.size()); ++r) {
    const Camera cam = frame_camera(o.views[r], lo, hi, o.width * ss, o.height * ss);
    for (size_t f = 0; f < frames.size(); ++f)
      for (size_t s = 0; s < sets.size(); ++s) {
        const size_t k = f * sets.size() + s;
        const LbsGpuBuffers& b = skinned[k];
        const MeshDraw draw{&b.posed, &b.posed_normals, &sc.colors[s], &indices, uint32_t(mesh.triangles.size())};
        const Image tile = downsample(renderer.render({draw}, cam, shading), ss);
        const int col = L.transpose ? r : int(k), row = L.transpose ? 0 : r;
        const int x = L.pad + col * (L.tile_w + L.pad), y = L.header + row * (L.tile_h + L.pad);
        std::string caption = view_name(o.views[r]);
        if (frames.size() > 1 || frames[0].label != "rest pose" || sets.size() == 1) caption += " " + frames[f].label;
        if (!sets[s].label.empty()) caption = sets[s].label + " " + caption;
        draw_text(sheet, x, y + L.scale, fit_text(caption, L.tile_w, L.scale), kInk, L.scale);
        blit(sheet, tile, x, y + L.line);
      }
  }
  draw_legend(sheet, L, o, mesh);
  return sheet;
}

void render_sheet(const GltfDocument& doc, const std::vector<WeightSet>& sets, const PreviewOptions& options,
                  const std::string& png) {
  write_png(render_sheet_image(doc, sets, options), png);
}

void render_sheet(const GltfDocument& doc, const PreviewOptions& options, const std::string& png) {
  render_sheet(doc, {original_weight_set(doc)}, options, png);
}

}  // namespace aiw
