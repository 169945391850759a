// A picture of a fitted anatomy (docs/anatomy-fit.md): the bones (ivory) and muscles (red, a shade per
// muscle) inside the character's skin drawn translucent, from the front and the side, so that one look
// says whether the fit is plausible.
//
// The meshes are turned into the usual preview frame first (up -> +Y, the character's front -> +Z),
// from the `up` and `anterior` the fit found. Translucency is composed on the CPU: the anatomy and the
// skin are rendered separately (opaque, depth-tested), and where the skin covers a pixel the result is
// 35% skin over the anatomy.
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "render/image.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

struct AnatomyPicture {
  std::string title;
  TriMesh skin;
  std::vector<TriMesh> bones, muscles;
  glm::dvec3 up{0, 1, 0}, anterior{0, 0, 1};
};

// Tiles of width x height pixels (front, side). Throws Error(Device) without a graphics queue.
Image render_anatomy_sheet(VulkanContext& ctx, const AnatomyPicture& picture, int width = 300, int height = 420);
void write_anatomy_sheet(VulkanContext& ctx, const AnatomyPicture& picture, const std::string& png, int width = 300,
                         int height = 420);

}  // namespace aiw
