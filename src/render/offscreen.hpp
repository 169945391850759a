// OffscreenRenderer: a headless Vulkan graphics pipeline (no window, no surface) that draws a triangle
// mesh into a colour + depth image of a fixed size and copies the picture into a host buffer.
//
// The mesh is pulled from storage buffers in the vertex shader (shaders/render_mesh.vert): positions
// and normals as vec4 per vertex (what gpu/lbs_gpu.hpp writes), colours vec4 per vertex, and 3 uint
// indices per triangle. Shading (shaders/render_lit.frag): colour * (ambient + diffuse * Lambert),
// two-sided; depth test on (less), no culling (real skins mix windings). R8G8B8A8_UNORM colour, D32 depth.
// Needs a queue with graphics (lavapipe's only queue has it); otherwise throws Error(Device).
#pragma once
#include "vk/vk_api.hpp"

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "vk/vk_buffer.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

struct MeshDraw {
  const Buffer* positions = nullptr;  // vec4 per vertex (xyz used)
  const Buffer* normals = nullptr;    // vec4 per vertex (xyz used, need not be unit)
  const Buffer* colors = nullptr;     // vec4 per vertex (rgb in 0..1)
  const Buffer* indices = nullptr;    // uint32 x 3 per triangle
  uint32_t triangles = 0;
};

struct Shading {
  float ambient = 0.40f, diffuse = 0.65f;
  Rgb background{236, 236, 236};
};

// Uploads host arrays into the buffers a MeshDraw needs (positions/normals xyz -> vec4).
struct MeshBuffers {
  Buffer positions, normals, colors, indices;
  uint32_t triangles = 0;
  MeshDraw draw() const { return {&positions, &normals, &colors, &indices, triangles}; }
};
MeshBuffers upload_mesh(VulkanContext& ctx, const std::vector<glm::vec3>& positions,
                        const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& colors,
                        const std::vector<glm::uvec3>& triangles);
// Buffers for colours and indices only, drawing positions/normals from existing (e.g. skinned) buffers.
Buffer upload_colors(VulkanContext& ctx, const std::vector<glm::vec3>& colors);
Buffer upload_indices(VulkanContext& ctx, const std::vector<glm::uvec3>& triangles);

class OffscreenRenderer {
 public:
  // width, height in 1..maxImageDimension2D (else Error(Usage)).
  OffscreenRenderer(VulkanContext& ctx, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // Draws `meshes` (one render pass, cleared to the background) as seen by `cam`; waits; returns the picture.
  Image render(const std::vector<MeshDraw>& meshes, const Camera& cam, const Shading& shading = {});

 private:
  VulkanContext& ctx_;
  int width_, height_;
  VkImage color_ = VK_NULL_HANDLE, depth_ = VK_NULL_HANDLE;
  VkDeviceMemory color_mem_ = VK_NULL_HANDLE, depth_mem_ = VK_NULL_HANDLE;
  VkImageView color_view_ = VK_NULL_HANDLE, depth_view_ = VK_NULL_HANDLE;
  VkRenderPass render_pass_ = VK_NULL_HANDLE;
  VkFramebuffer framebuffer_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkShaderModule vert_ = VK_NULL_HANDLE, frag_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  uint32_t pool_sets_ = 0;
  Buffer readback_;
  void destroy() noexcept;
  void create_image(VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect, VkImage& image,
                    VkDeviceMemory& memory, VkImageView& view);
};

}  // namespace aiw
