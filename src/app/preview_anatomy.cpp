// `aiw preview IN --anatomy MANIFEST|DIR -o OUT.png`: the bones and muscles of an anatomy (a fitted one,
// or any manifest) inside the character's translucent skin, front and side (render/anatomy_sheet.hpp).
#include <cstdio>
#include <filesystem>

#include "anatomy/fit_character.hpp"
#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/anatomy_manifest.hpp"
#include "render/anatomy_sheet.hpp"
#include "rig/humanoid.hpp"

namespace aiw {

int run_preview_anatomy(const PreviewCommand& cmd) {
  namespace fs = std::filesystem;
  std::string why;
  if (!vulkan_available(&why)) fail(ErrorKind::Device, "aiw preview draws with Vulkan and found no device: " + why);
  const std::string manifest =
      fs::is_directory(cmd.anatomy) ? (fs::path(cmd.anatomy) / "anatomy.json").string() : cmd.anatomy;
  const GltfDocument doc = load_gltf(cmd.input);
  const Character c = character_of(doc);
  const Anatomy anatomy = load_anatomy(manifest, doc);
  AnatomyPicture pic;
  pic.title = cmd.title.empty()
                  ? fs::path(cmd.input).filename().string() + " - anatomy " + fs::path(manifest).filename().string()
                  : cmd.title;
  pic.skin = c.mesh;
  for (const auto& b : anatomy.bones) pic.bones.push_back(b.mesh);
  for (const auto& m : anatomy.muscles) pic.muscles.push_back(m.mesh);
  try {  // the character's frame, as the fit reads it; glTF's convention for anything else
    const Humanoid h = analyse_humanoid(doc.skins[size_t(c.skin)], c.pose.position, c.mesh.positions, {});
    pic.up = h.up, pic.anterior = h.anterior;
  } catch (const Error&) {}
  int w = 300, h = 420;
  if (cmd.size != "240x320" && std::sscanf(cmd.size.c_str(), "%dx%d", &w, &h) != 2)
    fail(ErrorKind::Usage, "--size '" + cmd.size + "': write WxH");
  VulkanContext ctx;
  write_anatomy_sheet(ctx, pic, cmd.output, w, h);
  std::printf("wrote %s\n", cmd.output.c_str());
  return 0;
}

}  // namespace aiw
