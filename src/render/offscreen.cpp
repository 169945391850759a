#include "render/offscreen.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "shaders/registry.hpp"
#include "vk/vk_buffer.hpp"
#include "vk/vk_check.hpp"
#include "vk/vk_pipeline.hpp"

namespace aiw {

namespace {

constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr uint32_t kBindings = 4;
constexpr uint32_t kMaxDrawsPerRender = 64;

struct RenderPush {
  glm::mat4 view_proj;
  glm::vec4 to_light;
  glm::vec4 to_camera;
  glm::vec4 shading;
};
static_assert(sizeof(RenderPush) == 112, "push constants of shaders/render_mesh.vert");

glm::vec4 vec4_of(const glm::vec3& v, float w) { return {v, w}; }

}  // namespace

MeshBuffers upload_mesh(VulkanContext& ctx, const std::vector<glm::vec3>& positions,
                        const std::vector<glm::vec3>& normals, const std::vector<glm::vec3>& colors,
                        const std::vector<glm::uvec3>& triangles) {
  if (normals.size() != positions.size() || colors.size() != positions.size())
    fail(ErrorKind::Internal, "upload_mesh: positions, normals and colours differ in count");
  MeshBuffers b;
  std::vector<glm::vec4> p(positions.size()), n(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    p[i] = vec4_of(positions[i], 1.0f);
    n[i] = vec4_of(normals[i], 0.0f);
  }
  b.positions = Buffer(ctx, std::max<uint64_t>(16, p.size() * 16), MemoryUse::DeviceLocal, "preview positions");
  b.normals = Buffer(ctx, std::max<uint64_t>(16, n.size() * 16), MemoryUse::DeviceLocal, "preview normals");
  b.positions.upload(p);
  b.normals.upload(n);
  b.colors = upload_colors(ctx, colors);
  b.indices = upload_indices(ctx, triangles);
  b.triangles = uint32_t(triangles.size());
  return b;
}

Buffer upload_colors(VulkanContext& ctx, const std::vector<glm::vec3>& colors) {
  std::vector<glm::vec4> c(colors.size());
  for (size_t i = 0; i < colors.size(); ++i) c[i] = vec4_of(colors[i], 1.0f);
  Buffer b(ctx, std::max<uint64_t>(16, c.size() * 16), MemoryUse::DeviceLocal, "preview colours");
  b.upload(c);
  return b;
}

Buffer upload_indices(VulkanContext& ctx, const std::vector<glm::uvec3>& triangles) {
  Buffer b(ctx, std::max<uint64_t>(16, triangles.size() * 12), MemoryUse::DeviceLocal, "preview triangles");
  b.upload(triangles);
  return b;
}

namespace {

// One colour and one depth attachment, cleared; colour ends ready to copy out.
VkRenderPass make_render_pass(VkDevice dev) {
  VkAttachmentDescription att[2]{};
  att[0].format = kColorFormat;
  att[0].samples = VK_SAMPLE_COUNT_1_BIT;
  att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  att[0].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  att[1] = att[0];
  att[1].format = kDepthFormat;
  att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &color_ref;
  sub.pDepthStencilAttachment = &depth_ref;
  VkSubpassDependency deps[2]{};
  // In: earlier copies out of the colour image and earlier depth use before this pass writes them.
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                         VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                          VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  // Out: the colour writes (and the transition to TRANSFER_SRC) before the copy to the host buffer.
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo rpi{};
  rpi.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
  rpi.attachmentCount = 2;
  rpi.pAttachments = att;
  rpi.subpassCount = 1;
  rpi.pSubpasses = &sub;
  rpi.dependencyCount = 2;
  rpi.pDependencies = deps;
  VkRenderPass pass = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkCreateRenderPass(dev, &rpi, nullptr, &pass));
  return pass;
}

VkFramebuffer make_framebuffer(VkDevice dev, VkRenderPass pass, VkImageView color, VkImageView depth, int width,
                               int height) {
  VkImageView views[2] = {color, depth};
  VkFramebufferCreateInfo fbi{};
  fbi.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
  fbi.renderPass = pass;
  fbi.attachmentCount = 2;
  fbi.pAttachments = views;
  fbi.width = uint32_t(width);
  fbi.height = uint32_t(height);
  fbi.layers = 1;
  VkFramebuffer fb = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkCreateFramebuffer(dev, &fbi, nullptr, &fb));
  return fb;
}

// kBindings storage buffers, read by the vertex shader.
VkDescriptorSetLayout make_set_layout(VkDevice dev) {
  VkDescriptorSetLayoutBinding b[kBindings]{};
  for (uint32_t i = 0; i < kBindings; ++i) {
    b[i].binding = i;
    b[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    b[i].descriptorCount = 1;
    b[i].stageFlags = VK_SHADER_STAGE_VERTEX_BIT;
  }
  VkDescriptorSetLayoutCreateInfo dli{};
  dli.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  dli.bindingCount = kBindings;
  dli.pBindings = b;
  VkDescriptorSetLayout layout = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkCreateDescriptorSetLayout(dev, &dli, nullptr, &layout));
  return layout;
}

VkPipelineLayout make_pipeline_layout(VkDevice dev, VkDescriptorSetLayout set_layout) {
  VkPushConstantRange pr{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(RenderPush)};
  VkPipelineLayoutCreateInfo pli{};
  pli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &set_layout;
  pli.pushConstantRangeCount = 1;
  pli.pPushConstantRanges = &pr;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkCreatePipelineLayout(dev, &pli, nullptr, &layout));
  return layout;
}

// Vertex pulling (no vertex input), triangles, no culling, depth test, one colour attachment.
VkPipeline make_pipeline(VkDevice dev, VkPipelineLayout layout, VkRenderPass pass, VkShaderModule vert,
                         VkShaderModule frag, int width, int height) {
  VkPipelineShaderStageCreateInfo st[2]{};
  st[0].sType = st[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  st[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  st[0].module = vert;
  st[0].pName = "main";
  st[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  st[1].module = frag;
  st[1].pName = "main";
  VkPipelineVertexInputStateCreateInfo vi{};
  vi.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
  VkPipelineInputAssemblyStateCreateInfo ia{};
  ia.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkViewport vp{0, 0, float(width), float(height), 0.0f, 1.0f};
  VkRect2D sc{{0, 0}, {uint32_t(width), uint32_t(height)}};
  VkPipelineViewportStateCreateInfo vs{};
  vs.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
  vs.viewportCount = 1;
  vs.pViewports = &vp;
  vs.scissorCount = 1;
  vs.pScissors = &sc;
  VkPipelineRasterizationStateCreateInfo rs{};
  rs.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{};
  ms.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{};
  ds.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
  ds.depthTestEnable = VK_TRUE;
  ds.depthWriteEnable = VK_TRUE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS;
  VkPipelineColorBlendAttachmentState cba{};
  cba.colorWriteMask =
      VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo cb{};
  cb.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO;
  cb.attachmentCount = 1;
  cb.pAttachments = &cba;
  VkGraphicsPipelineCreateInfo gpi{};
  gpi.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
  gpi.stageCount = 2;
  gpi.pStages = st;
  gpi.pVertexInputState = &vi;
  gpi.pInputAssemblyState = &ia;
  gpi.pViewportState = &vs;
  gpi.pRasterizationState = &rs;
  gpi.pMultisampleState = &ms;
  gpi.pDepthStencilState = &ds;
  gpi.pColorBlendState = &cb;
  gpi.layout = layout;
  gpi.renderPass = pass;
  gpi.subpass = 0;
  VkPipeline pipeline = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &gpi, nullptr, &pipeline));
  return pipeline;
}

VkDescriptorPool make_pool(VkDevice dev) {
  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindings * kMaxDrawsPerRender};
  VkDescriptorPoolCreateInfo dpi{};
  dpi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  dpi.maxSets = kMaxDrawsPerRender;
  dpi.poolSizeCount = 1;
  dpi.pPoolSizes = &ps;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkCreateDescriptorPool(dev, &dpi, nullptr, &pool));
  return pool;
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(VulkanContext& ctx, int width, int height)
    : ctx_(ctx), width_(width), height_(height) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(ctx.physical_device(), &props);
  const int max_dim = int(props.limits.maxImageDimension2D);
  if (width < 1 || height < 1 || width > max_dim || height > max_dim)
    fail(ErrorKind::Usage, "picture size " + std::to_string(width) + "x" + std::to_string(height) +
                               " is outside what the Vulkan device can render (1.." + std::to_string(max_dim) +
                               " a side, supersampling included): ask for a smaller --size");
  uint32_t nf = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical_device(), &nf, nullptr);
  std::vector<VkQueueFamilyProperties> fam(nf);
  vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical_device(), &nf, fam.data());
  if (!(fam[ctx.queue_family()].queueFlags & VK_QUEUE_GRAPHICS_BIT))
    fail(ErrorKind::Device, "the Vulkan queue aiw uses on " + ctx.info().name +
                                " cannot draw (no graphics); pick another device with AIW_VK_DEVICE (e.g. llvmpipe)");
  const VkDevice dev = ctx.device();
  try {
    create_image(kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                 VK_IMAGE_ASPECT_COLOR_BIT, color_, color_mem_, color_view_);
    create_image(kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, depth_,
                 depth_mem_, depth_view_);
    render_pass_ = make_render_pass(dev);
    framebuffer_ = make_framebuffer(dev, render_pass_, color_view_, depth_view_, width, height);
    set_layout_ = make_set_layout(dev);
    layout_ = make_pipeline_layout(dev, set_layout_);
    vert_ = create_shader_module(dev, shaders::render_mesh());
    frag_ = create_shader_module(dev, shaders::render_lit());
    pipeline_ = make_pipeline(dev, layout_, render_pass_, vert_, frag_, width, height);
    pool_ = make_pool(dev);
    readback_ = Buffer(ctx, uint64_t(width) * height * 4, MemoryUse::HostVisible, "rendered picture read-back");
  } catch (...) {
    destroy();
    throw;
  }
}

OffscreenRenderer::~OffscreenRenderer() { destroy(); }

void OffscreenRenderer::destroy() noexcept {
  const VkDevice dev = ctx_.device();
  readback_ = Buffer();
  if (pool_) vkDestroyDescriptorPool(dev, pool_, nullptr);
  if (pipeline_) vkDestroyPipeline(dev, pipeline_, nullptr);
  if (vert_) vkDestroyShaderModule(dev, vert_, nullptr);
  if (frag_) vkDestroyShaderModule(dev, frag_, nullptr);
  if (layout_) vkDestroyPipelineLayout(dev, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(dev, set_layout_, nullptr);
  if (framebuffer_) vkDestroyFramebuffer(dev, framebuffer_, nullptr);
  if (render_pass_) vkDestroyRenderPass(dev, render_pass_, nullptr);
  if (color_view_) vkDestroyImageView(dev, color_view_, nullptr);
  if (depth_view_) vkDestroyImageView(dev, depth_view_, nullptr);
  if (color_) vkDestroyImage(dev, color_, nullptr);
  if (depth_) vkDestroyImage(dev, depth_, nullptr);
  if (color_mem_) vkFreeMemory(dev, color_mem_, nullptr);
  if (depth_mem_) vkFreeMemory(dev, depth_mem_, nullptr);
  pool_ = VK_NULL_HANDLE;
  pipeline_ = VK_NULL_HANDLE;
  vert_ = frag_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
  framebuffer_ = VK_NULL_HANDLE;
  render_pass_ = VK_NULL_HANDLE;
  color_view_ = depth_view_ = VK_NULL_HANDLE;
  color_ = depth_ = VK_NULL_HANDLE;
  color_mem_ = depth_mem_ = VK_NULL_HANDLE;
}

void OffscreenRenderer::create_image(VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                                     VkImage& image, VkDeviceMemory& memory, VkImageView& view) {
  const VkDevice dev = ctx_.device();
  VkImageCreateInfo ii{};
  ii.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  ii.imageType = VK_IMAGE_TYPE_2D;
  ii.format = format;
  ii.extent = {uint32_t(width_), uint32_t(height_), 1};
  ii.mipLevels = 1;
  ii.arrayLayers = 1;
  ii.samples = VK_SAMPLE_COUNT_1_BIT;
  ii.tiling = VK_IMAGE_TILING_OPTIMAL;
  ii.usage = usage;
  ii.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  AIW_VK_CHECK(vkCreateImage(dev, &ii, nullptr, &image));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev, image, &req);
  VkMemoryAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  ai.allocationSize = req.size;
  const int type =
      find_memory_type(ctx_.memory_properties(), req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (type < 0) fail(ErrorKind::Device, "no Vulkan memory type for the preview's images");
  ai.memoryTypeIndex = uint32_t(type);
  AIW_VK_CHECK(vkAllocateMemory(dev, &ai, nullptr, &memory));
  AIW_VK_CHECK(vkBindImageMemory(dev, image, memory, 0));
  VkImageViewCreateInfo vi{};
  vi.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  vi.image = image;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {aspect, 0, 1, 0, 1};
  AIW_VK_CHECK(vkCreateImageView(dev, &vi, nullptr, &view));
}

Image OffscreenRenderer::render(const std::vector<MeshDraw>& meshes, const Camera& cam, const Shading& shading) {
  if (meshes.size() > kMaxDrawsPerRender)
    fail(ErrorKind::Internal, "OffscreenRenderer::render: more than " + std::to_string(kMaxDrawsPerRender) + " meshes");
  const VkDevice dev = ctx_.device();
  AIW_VK_CHECK(vkResetDescriptorPool(dev, pool_, 0));
  std::vector<VkDescriptorSet> sets;
  for (const MeshDraw& m : meshes) {
    if (m.triangles == 0) {
      sets.push_back(VK_NULL_HANDLE);
      continue;
    }
    VkDescriptorSetAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    ai.descriptorPool = pool_;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &set_layout_;
    VkDescriptorSet set = VK_NULL_HANDLE;
    AIW_VK_CHECK(vkAllocateDescriptorSets(dev, &ai, &set));
    const Buffer* bufs[kBindings] = {m.positions, m.normals, m.colors, m.indices};
    VkDescriptorBufferInfo info[kBindings];
    VkWriteDescriptorSet w[kBindings]{};
    for (uint32_t i = 0; i < kBindings; ++i) {
      info[i] = {bufs[i]->handle(), 0, VK_WHOLE_SIZE};
      w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      w[i].dstSet = set;
      w[i].dstBinding = i;
      w[i].descriptorCount = 1;
      w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      w[i].pBufferInfo = &info[i];
    }
    vkUpdateDescriptorSets(dev, kBindings, w, 0, nullptr);
    sets.push_back(set);
  }
  RenderPush push{};
  push.view_proj = cam.view_proj;
  push.to_light = glm::vec4(cam.to_light, 0.0f);
  push.to_camera = glm::vec4(cam.to_camera, 0.0f);
  push.shading = glm::vec4(shading.ambient, shading.diffuse, 0.0f, 0.0f);
  ctx_.run_once([&](VkCommandBuffer cb) {
    VkClearValue clear[2]{};
    clear[0].color = {
        {shading.background[0] / 255.0f, shading.background[1] / 255.0f, shading.background[2] / 255.0f, 1.0f}};
    clear[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
    bi.renderPass = render_pass_;
    bi.framebuffer = framebuffer_;
    bi.renderArea = {{0, 0}, {uint32_t(width_), uint32_t(height_)}};
    bi.clearValueCount = 2;
    bi.pClearValues = clear;
    vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    for (size_t i = 0; i < meshes.size(); ++i) {
      if (!sets[i]) continue;
      vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &sets[i], 0, nullptr);
      vkCmdDraw(cb, 3 * meshes[i].triangles, 1, 0, 0);
    }
    vkCmdEndRenderPass(cb);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {uint32_t(width_), uint32_t(height_), 1};
    vkCmdCopyImageToBuffer(cb, color_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.handle(), 1, &region);
  });
  Image img(width_, height_);
  std::memcpy(img.rgba.data(), readback_.mapped(), img.rgba.size());
  for (size_t i = 0; i < size_t(width_) * height_; ++i) img.rgba[4 * i + 3] = 255;
  return img;
}

}  // namespace aiw
