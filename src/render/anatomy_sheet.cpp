#include "render/anatomy_sheet.hpp"

#include <algorithm>

#include "anatomy/mesh_measure.hpp"
#include "render/camera.hpp"
#include "render/font.hpp"
#include "render/offscreen.hpp"

namespace aiw {
namespace {

const Rgb kPaper{250, 250, 247}, kInk{30, 30, 30}, kKey{255, 0, 255};
constexpr int kSuper = 2;

struct Colored {
  TriMesh mesh;
  std::vector<glm::vec3> colors;
};

// Bind space -> preview frame: x = the character's left, y = up, z = its front.
TriMesh to_view(const TriMesh& m, const glm::dvec3& up, const glm::dvec3& anterior) {
  const glm::dvec3 right = glm::normalize(glm::cross(anterior, up));
  TriMesh out = m;
  for (auto& v : out.positions) {
    const glm::dvec3 p(v);
    v = glm::vec3(float(-glm::dot(p, right)), float(glm::dot(p, up)), float(glm::dot(p, anterior)));
  }
  return out;
}

void add(Colored& c, const TriMesh& m, const glm::vec3& color) {
  const size_t base = c.mesh.positions.size();
  c.mesh.append(m);
  c.colors.resize(base + m.positions.size(), color);
}

// The picture of `c` with pixels of the key colour where nothing was drawn.
Image draw(VulkanContext& ctx, OffscreenRenderer& r, const Colored& c, const Camera& cam) {
  Shading sh;
  sh.background = kKey;
  if (c.mesh.triangles.empty()) return Image(r.width(), r.height(), kKey);
  const MeshBuffers b = upload_mesh(ctx, c.mesh.positions, vertex_normals(c.mesh), c.colors, c.mesh.triangles);
  return r.render({b.draw()}, cam, sh);
}

Image compose(const Image& anatomy, const Image& skin) {
  Image out(anatomy.width, anatomy.height, kPaper);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const Rgb a = anatomy.rgb(x, y), s = skin.rgb(x, y);
      const bool has_a = a != kKey, has_s = s != kKey;
      Rgb base = has_a ? a : kPaper;
      uint8_t* o = out.at(x, y);
      for (int k = 0; k < 3; ++k)
        o[k] = has_s ? uint8_t(0.65 * base[size_t(k)] + 0.35 * s[size_t(k)] + 0.5) : base[size_t(k)];
    }
  return out;
}

}  // namespace

Image render_anatomy_sheet(VulkanContext& ctx, const AnatomyPicture& pic, int width, int height) {
  Colored anatomy, skin;
  for (const auto& b : pic.bones) add(anatomy, to_view(b, pic.up, pic.anterior), {0.93f, 0.89f, 0.78f});
  for (size_t m = 0; m < pic.muscles.size(); ++m) {
    const float shade = 0.55f + 0.35f * float((m * 7) % 11) / 10.0f;
    add(anatomy, to_view(pic.muscles[m], pic.up, pic.anterior), {0.85f * shade + 0.1f, 0.25f * shade, 0.22f * shade});
  }
  add(skin, to_view(pic.skin, pic.up, pic.anterior), {0.55f, 0.62f, 0.75f});
  const glm::vec3 lo = glm::vec3(skin.mesh.bbox_min()), hi = glm::vec3(skin.mesh.bbox_max());
  const int scale = width >= 300 ? 2 : 1, line = (kGlyphLine + 3) * scale, pad = 6 * scale;
  const int sheet_w = std::max(pad + 2 * (width + pad), text_width(pic.title, scale) + 2 * pad);
  Image sheet(sheet_w, line + pad + line + height + pad, kPaper);
  draw_text(sheet, pad, pad, pic.title, kInk, scale);
  OffscreenRenderer r(ctx, width * kSuper, height * kSuper);
  const View views[2] = {View::Front, View::Side};
  for (int v = 0; v < 2; ++v) {
    const Camera cam = frame_camera(views[v], lo, hi, width * kSuper, height * kSuper);
    const Image tile = downsample(compose(draw(ctx, r, anatomy, cam), draw(ctx, r, skin, cam)), kSuper);
    const int x = pad + v * (width + pad), y = line + pad;
    draw_text(sheet, x, y, v == 0 ? "front" : "side (left)", kInk, scale);
    blit(sheet, tile, x, y + line);
  }
  return sheet;
}

void write_anatomy_sheet(VulkanContext& ctx, const AnatomyPicture& pic, const std::string& png, int width, int height) {
  write_png(render_anatomy_sheet(ctx, pic, width, height), png);
}

}  // namespace aiw
