// `aiw preview IN -o OUT.png`: a picture of the posed, skinned mesh and of its weights (render/preview.hpp,
// docs/preview.md).
#include <cstdio>
#include <sstream>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/gltf_io.hpp"
#include "render/preview.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

void add_preview_command(CLI::App& app, PreviewCommand& cmd) {
  CLI::App* c = app.add_subcommand("preview", "render the posed mesh, or its weights, to a PNG (headless Vulkan)");
  c->add_option("input", cmd.input, "rigged glTF (.glb/.gltf) with weights")->required()->check(CLI::ExistingFile);
  c->add_option("-o,--output", cmd.output, "the picture (.png)")->required();
  c->add_option("--view", cmd.view,
                "front, back, side, all, or a comma list (front looks down -Z at a +Z-facing character)")
      ->default_val("front");
  c->add_option("--animation", cmd.animation, "pose from this glTF animation (name or index)");
  c->add_option("--time", cmd.time, "seconds into --animation (default: its start)")->check(CLI::NonNegativeNumber);
  c->add_option("--pose", cmd.pose, "pose file (JSON joint rotations, see docs/preview.md), applied on top");
  c->add_option("--frames", cmd.frames, "contact sheet: this many frames from the first to the last keyframe")
      ->check(CLI::Range(1, 64));
  c->add_option("--color", cmd.color,
                "shaded, dominant (largest-weight bone, with legend) or bone (heat map of --bone)");
  c->add_option("--bone", cmd.bone, "the joint of --color bone (implies it)");
  c->add_option("--size", cmd.size, "one view's size in pixels, WxH")->default_val("240x320");
  c->add_option("--supersample", cmd.supersample, "render at this factor and filter down (1 = off)")
      ->default_val(2)
      ->check(CLI::Range(1, 4));
  c->add_option("--title", cmd.title, "first line of the picture (default: file name and colour mode)");
  c->add_option("--anatomy", cmd.anatomy,
                "instead: the anatomy (a manifest, or the folder of aiw anatomy fit) inside the translucent skin, "
                "front and side");
}

static std::vector<View> parse_views(const std::string& spec) {
  std::vector<View> views;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "all") {
      views.insert(views.end(), {View::Front, View::Back, View::Side});
    } else if (!item.empty()) {
      views.push_back(parse_view(item));
    }
  }
  if (views.empty()) fail(ErrorKind::Usage, "--view: name at least one of front, back, side, all");
  return views;
}

static void parse_size(const std::string& spec, int& w, int& h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(spec.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X') || a < 16 || b < 16 ||
      a > 4096 || b > 4096)
    fail(ErrorKind::Usage, "--size '" + spec + "': write WxH, e.g. 240x320, each side 16..4096");
  w = a;
  h = b;
}

int run_preview(const PreviewCommand& cmd) {
  if (!cmd.anatomy.empty()) return run_preview_anatomy(cmd);
  PreviewOptions o;
  o.views = parse_views(cmd.view);
  parse_size(cmd.size, o.width, o.height);
  o.supersample = cmd.supersample;
  o.title = cmd.title;
  o.bone = cmd.bone;
  o.color = cmd.color.empty() ? (cmd.bone.empty() ? PreviewColor::Shaded : PreviewColor::Bone)
                              : parse_preview_color(cmd.color);
  if (!cmd.bone.empty() && o.color != PreviewColor::Bone)
    fail(ErrorKind::Usage, "--bone goes with --color bone (got --color " + cmd.color + ")");
  if (cmd.frames > 0 && cmd.time >= 0)
    fail(ErrorKind::Usage, "--frames takes its times from the animation; leave out --time");
  o.animation = cmd.animation;
  if (cmd.time >= 0) {
    o.time = cmd.time;
    if (o.animation.empty()) o.animation = "0";
  }
  o.frames = cmd.frames;
  o.pose_file = cmd.pose;
  std::string why;
  if (!vulkan_available(&why)) fail(ErrorKind::Device, "aiw preview draws with Vulkan and found no device: " + why);
  const GltfDocument doc = load_gltf(cmd.input);
  render_sheet(doc, o, cmd.output);
  std::printf("wrote %s\n", cmd.output.c_str());
  return 0;
}

}  // namespace aiw
