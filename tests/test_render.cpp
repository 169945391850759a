// Tests of the headless renderer and the preview sheet (src/render/*): properties that must hold on
// synthetic scenes, not golden images. A unit quad's silhouette covers the pixels its corners project
// to (within 2 pixels); the view convention puts +X on the right of the front view and the left of the
// back view; the depth test keeps the nearer surface; a bar skinned by two bones with weights 1 and 0 at
// its ends is reddest over the end whose weight is 1 in that bone's heat map; the sheet of a bundled model
// has the layout it promises. Validation on, images <= 256 x 256, supersampling off.
#include <catch2/catch.hpp>

#include <stb_image.h>

#include <set>

#include "core/error.hpp"
#include "gpu/lbs_gpu.hpp"
#include "io/gltf_io.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/font.hpp"
#include "render/image.hpp"
#include "render/offscreen.hpp"
#include "render/preview.hpp"
#include "test_gpu_context.hpp"
#include "test_util.hpp"

using namespace aiw;

namespace {

const Rgb kBackground{236, 236, 236};

struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // covered pixels [x0, x1] x [y0, y1]
  int count = 0;
};

Box covered(const Image& img) {
  Box b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.rgb(x, y) != kBackground) {
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
        ++b.count;
      }
  return b;
}

// A quad in the plane z = `z` over [x0, x1] x [y0, y1], normal +Z.
void add_quad(std::vector<glm::vec3>& p, std::vector<glm::vec3>& n, std::vector<glm::vec3>& c,
              std::vector<glm::uvec3>& t, float x0, float x1, float y0, float y1, float z, glm::vec3 color) {
  const uint32_t b = uint32_t(p.size());
  p.insert(p.end(), {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}});
  n.insert(n.end(), 4, glm::vec3(0, 0, 1));
  c.insert(c.end(), 4, color);
  t.push_back({b, b + 1, b + 2});
  t.push_back({b, b + 2, b + 3});
}

Image draw(VulkanContext& ctx, OffscreenRenderer& r, const std::vector<glm::vec3>& p, const std::vector<glm::vec3>& n,
           const std::vector<glm::vec3>& c, const std::vector<glm::uvec3>& t, View view) {
  const MeshBuffers m = upload_mesh(ctx, p, n, c, t);
  const Camera cam = frame_camera(view, glm::vec3(-1), glm::vec3(1), r.width(), r.height(), 0.0f);
  return r.render({m.draw()}, cam);
}

}  // namespace

TEST_CASE("render: the silhouette of a unit quad covers the pixels its corners project to", "[gpu][render]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  OffscreenRenderer r(*ctx, 128, 128);
  std::vector<glm::vec3> p, n, c;
  std::vector<glm::uvec3> t;
  add_quad(p, n, c, t, -0.5f, 0.5f, -0.5f, 0.5f, 0.0f, {0.8f, 0.2f, 0.2f});
  // Framed on [-1, 1]^3 with no margin: the quad is the middle half of the picture, pixels 32..95.
  for (View v : {View::Front, View::Back}) {
    const Box b = covered(draw(*ctx, r, p, n, c, t, v));
    INFO(view_name(v) << ": covered x " << b.x0 << ".." << b.x1 << ", y " << b.y0 << ".." << b.y1);
    CHECK(std::abs(b.x0 - 32) <= 2);
    CHECK(std::abs(b.x1 - 95) <= 2);
    CHECK(std::abs(b.y0 - 32) <= 2);
    CHECK(std::abs(b.y1 - 95) <= 2);
    CHECK(std::abs(b.count - 64 * 64) <= 4 * 64 * 2);
  }
  // Seen edge-on from the side the quad is (almost) invisible.
  CHECK(covered(draw(*ctx, r, p, n, c, t, View::Side)).count <= 2 * 128);
  test::check_validation_clean(*ctx);
}

TEST_CASE(
    "render: the view convention puts +X right and +Y up in front and mirrors X in back and shows -Z right in side",
    "[gpu][render]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  OffscreenRenderer r(*ctx, 64, 64);
  std::vector<glm::vec3> p, n, c;
  std::vector<glm::uvec3> t;
  add_quad(p, n, c, t, 0.25f, 0.75f, 0.25f, 0.75f, 0.0f, {0.2f, 0.2f, 0.8f});  // upper right in +X, +Y
  const Box front = covered(draw(*ctx, r, p, n, c, t, View::Front));
  CHECK(front.x0 >= 32);
  CHECK(front.y1 < 32);  // image rows grow downwards
  const Box back = covered(draw(*ctx, r, p, n, c, t, View::Back));
  CHECK(back.x1 < 32);
  CHECK(back.y1 < 32);
  // A quad in the plane x = 0 over z in [-0.75, -0.25]: the side view (from +X) shows -Z on the right.
  std::vector<glm::vec3> q = {{0, 0.25f, -0.75f}, {0, 0.25f, -0.25f}, {0, 0.75f, -0.25f}, {0, 0.75f, -0.75f}};
  const Box side = covered(draw(*ctx, r, q, std::vector<glm::vec3>(4, {1, 0, 0}), c, t, View::Side));
  CHECK(side.count > 100);
  CHECK(side.x0 >= 32);
  test::check_validation_clean(*ctx);
}

TEST_CASE("render: the depth test keeps the nearer of two overlapping quads", "[gpu][render]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  OffscreenRenderer r(*ctx, 64, 64);
  std::vector<glm::vec3> p, n, c;
  std::vector<glm::uvec3> t;
  add_quad(p, n, c, t, -0.5f, 0.5f, -0.5f, 0.5f, 0.5f, {1, 0, 0});   // red, nearer to the front camera
  add_quad(p, n, c, t, -0.5f, 0.5f, -0.5f, 0.5f, -0.5f, {0, 0, 1});  // blue, nearer to the back camera
  const Image front = draw(*ctx, r, p, n, c, t, View::Front);
  const Image back = draw(*ctx, r, p, n, c, t, View::Back);
  const Rgb f = front.rgb(32, 32), b = back.rgb(32, 32);
  INFO("front centre " << int(f[0]) << "," << int(f[1]) << "," << int(f[2]) << "; back centre " << int(b[0]) << ","
                       << int(b[1]) << "," << int(b[2]));
  CHECK(f[0] > 100);
  CHECK(f[2] == 0);
  CHECK(b[2] > 100);
  CHECK(b[0] == 0);
  test::check_validation_clean(*ctx);
}

TEST_CASE("render: a bone's heat map is hottest where its weight is 1", "[gpu][render]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  // A bar along x in [-1, 1] (a thin box of 20 segments), bone 0's weight 1 at x = -1 falling linearly
  // to 0 at x = 1, bone 1 the rest. Bone 1 bends the right half a little so the skinning is exercised.
  std::vector<glm::vec3> rest;
  std::vector<glm::uvec3> tris;
  std::vector<std::array<uint16_t, kMaxInfluences>> joints;
  std::vector<std::array<float, kMaxInfluences>> weights;
  const int seg = 20;
  for (int i = 0; i <= seg; ++i) {
    const float x = -1.0f + 2.0f * float(i) / seg;
    for (int k = 0; k < 4; ++k) {
      rest.push_back({x, (k & 1) ? 0.1f : -0.1f, (k & 2) ? 0.1f : -0.1f});
      std::array<uint16_t, kMaxInfluences> j{};
      std::array<float, kMaxInfluences> w{};
      j[1] = 1;
      w[0] = 1.0f - float(i) / seg;
      w[1] = 1.0f - w[0];
      joints.push_back(j);
      weights.push_back(w);
    }
  }
  for (uint32_t i = 0; i < uint32_t(seg); ++i) {
    const uint32_t a = 4 * i, b = 4 * (i + 1);
    const uint32_t faces[4][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}};  // the four long sides
    for (const auto& f : faces) {
      tris.push_back({a + f[0], b + f[0], b + f[1]});
      tris.push_back({a + f[0], b + f[1], a + f[1]});
    }
  }
  const auto normals = vertex_normals(rest, tris);
  const std::vector<glm::dmat4> skin = {
      glm::dmat4(1.0), glm::dmat4(glm::dvec4(1, 0.05, 0, 0), glm::dvec4(-0.05, 1, 0, 0), glm::dvec4(0, 0, 1, 0),
                                  glm::dvec4(0, 0, 0, 1))};
  const LbsGpuBuffers skinned = skin_positions_normals_gpu_buffers(*ctx, rest, normals, joints, weights, skin);
  std::vector<glm::vec3> colors;
  for (const auto& w : weights) colors.push_back(heat_color(w[0]));
  const Buffer color_buf = upload_colors(*ctx, colors);
  const Buffer index_buf = upload_indices(*ctx, tris);
  OffscreenRenderer r(*ctx, 128, 64);
  const Camera cam = frame_camera(View::Front, {-1.1f, -0.4f, -0.2f}, {1.1f, 0.4f, 0.2f}, 128, 64);
  const Image img =
      r.render({{&skinned.posed, &skinned.posed_normals, &color_buf, &index_buf, uint32_t(tris.size())}}, cam);
  // Redness R / (R + G + B) of the bar's pixels, in 8 bands of columns from x = -1 to x = 1.
  const float x_left = project_to_pixel(cam, {-1, 0, 0}).x, x_right = project_to_pixel(cam, {1, 0, 0}).x;
  std::vector<double> red(8, 0), count(8, 0);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb c = img.rgb(x, y);
      if (c == kBackground || x + 0.5f < x_left || x + 0.5f > x_right) continue;
      const int band = std::min(7, int(8 * (x + 0.5f - x_left) / (x_right - x_left)));
      red[band] += double(c[0]) / std::max(1, int(c[0]) + c[1] + c[2]);
      count[band] += 1;
    }
  for (int b = 0; b < 8; ++b) {
    REQUIRE(count[b] > 0);
    red[b] /= count[b];
  }
  INFO("redness by band: " << red[0] << " " << red[1] << " " << red[2] << " " << red[3] << " " << red[4] << " "
                           << red[5] << " " << red[6] << " " << red[7]);
  for (int b = 1; b < 8; ++b) CHECK(red[0] > red[b]);
  CHECK(red[0] > 0.6);
  CHECK(red[7] < 0.2);
  test::check_validation_clean(*ctx);
}

TEST_CASE("render: the 5x7 font draws its glyph bits and lower case as upper case", "[render]") {
  Image a(20, 10, {0, 0, 0}), b(20, 10, {0, 0, 0});
  draw_text(a, 1, 1, "A1", {255, 255, 255});
  draw_text(b, 1, 1, "a1", {255, 255, 255});
  CHECK(a.rgba == b.rgba);
  int bits = 0, lit = 0;
  for (char ch : std::string("A1"))
    for (int r = 0; r < kGlyphHeight; ++r) bits += __builtin_popcount(glyph_rows(ch)[r]);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) lit += a.rgb(x, y)[0] == 255;
  CHECK(lit == bits);
  CHECK(text_width("A1") == 11);
  CHECK(glyph_rows('~') == glyph_rows('?'));
}

TEST_CASE("preview: a sheet of a bundled model has a row per view and a tile per frame and a legend", "[gpu][render]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const GltfDocument doc = load_gltf(test::data_path("rigged/khronos-CesiumMan/CesiumMan.glb").string());
  PreviewOptions o;
  o.context = ctx;
  o.views = {View::Front, View::Back, View::Side};
  o.color = PreviewColor::Dominant;
  o.frames = 3;
  o.width = 48;
  o.height = 64;
  o.supersample = 1;
  const Image sheet = render_sheet_image(doc, {original_weight_set(doc)}, o);
  CHECK(sheet.width > 3 * 48);
  CHECK(sheet.height >= 3 * 64);
  CHECK(sheet.width <= 1024);
  // Many distinct bone colours appear.
  std::set<std::array<uint8_t, 3>> colours;
  for (int y = 0; y < sheet.height; ++y)
    for (int x = 0; x < sheet.width; ++x) colours.insert(sheet.rgb(x, y));
  CHECK(colours.size() > 20);

  o.color = PreviewColor::Bone;
  o.bone = "no such bone";
  try {
    render_sheet_image(doc, {original_weight_set(doc)}, o);
    FAIL("an unknown bone must be an error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::Usage);
    CHECK_THAT(e.what(), Catch::Contains(doc.skins[0].joints[0].name));
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("preview: the command line writes PNGs and names the joints of an unknown bone", "[gpu][render][cli]") {
  VulkanContext* ctx = test::gpu_test_context();  // also points the child process at lavapipe
  if (!ctx) return;
  test::TempDir dir("aiw-preview");
  const std::string in = test::shell_quote(test::data_path("rigged/khronos-RiggedSimple/RiggedSimple.glb").string());
  const std::string out = (dir / "p.png").string();
  auto r = test::run_command(std::string(AIW_EXE) + " preview " + in + " -o " + test::shell_quote(out) +
                             " --view all --size 64x80 --supersample 1 --animation 0 --time 0.5 --color dominant");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  int w = 0, h = 0, comp = 0;
  unsigned char* px = stbi_load(out.c_str(), &w, &h, &comp, 3);
  REQUIRE(px != nullptr);
  stbi_image_free(px);
  CHECK(w >= 3 * 64);
  CHECK(h >= 80);
  r = test::run_command(std::string(AIW_EXE) + " preview " + in + " -o " + test::shell_quote(out) +
                        " --bone nope --size 64x80");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("no joint named 'nope'"));
  r = test::run_command(std::string(AIW_EXE) + " preview " + in + " -o " + test::shell_quote(out) + " --view top");
  CHECK(r.exit_code == 2);
  // Two weight sets side by side (here the same file twice).
  const std::string sbs = (dir / "sbs.png").string();
  r = test::run_command(std::string(AIW_EXE) + " compare " + in + " " + in + " --poses 1 --side-by-side " +
                        test::shell_quote(sbs));
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(std::filesystem::exists(sbs));
}
