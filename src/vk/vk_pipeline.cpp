// ComputePipeline (SPIR-V -> pipeline, workgroup size from the module) and CommandRecorder.
#include "vk/vk_pipeline.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "vk/vk_check.hpp"

namespace aiw {
namespace {

constexpr uint32_t kSetsPerPool = 64;
constexpr uint32_t kMaxBindings = 16;
constexpr uint32_t kMaxTimestamps = 256;

}  // namespace

VkShaderModule create_shader_module(VkDevice device, const ShaderCode& code) {
  VkShaderModuleCreateInfo ci{};
  ci.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  ci.codeSize = code.bytes;
  ci.pCode = code.words;
  VkShaderModule m = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkCreateShaderModule(device, &ci, nullptr, &m));
  return m;
}

void spirv_local_size(const uint32_t* words, size_t bytes, uint32_t out[3]) {
  const size_t n = bytes / 4;
  if (n < 5 || words[0] != 0x07230203u) fail(ErrorKind::Internal, "embedded shader is not SPIR-V");
  for (size_t i = 5; i < n;) {
    const uint32_t count = words[i] >> 16, opcode = words[i] & 0xFFFFu;
    if (count == 0 || i + count > n) break;
    if (opcode == 16 /* OpExecutionMode */ && count >= 6 && words[i + 2] == 17 /* LocalSize */) {
      out[0] = words[i + 3], out[1] = words[i + 4], out[2] = words[i + 5];
      return;
    }
    i += count;
  }
  fail(ErrorKind::Internal, "embedded shader declares no literal workgroup size (local_size_x/y/z)");
}

ComputePipeline::ComputePipeline(VulkanContext& ctx, const ShaderCode& code, uint32_t bindings, uint32_t push_bytes,
                                 const std::vector<uint32_t>& specialization)
    : ctx_(ctx), name_(code.name), bindings_(bindings), push_bytes_(push_bytes) {
  spirv_local_size(code.words, code.bytes, local_size_);
  const DeviceInfo& info = ctx.info();
  if (invocations_per_group() > info.max_workgroup_invocations || local_size_[0] > info.max_workgroup_size[0] ||
      local_size_[1] > info.max_workgroup_size[1] || local_size_[2] > info.max_workgroup_size[2])
    fail(ErrorKind::Device, "shader " + name_ + ": workgroup " + std::to_string(local_size_[0]) + "x" +
                                std::to_string(local_size_[1]) + "x" + std::to_string(local_size_[2]) +
                                " is larger than the device allows");
  if (push_bytes > info.max_push_constants)
    fail(ErrorKind::Device, "shader " + name_ + ": " + std::to_string(push_bytes) +
                                " bytes of push constants, the device allows " +
                                std::to_string(info.max_push_constants));
  if (bindings > kMaxBindings) fail(ErrorKind::Internal, "shader " + name_ + ": too many bindings");
  VkDevice dev = ctx.device();
  try {
    module_ = create_shader_module(dev, code);
    std::vector<VkDescriptorSetLayoutBinding> b(bindings);
    for (uint32_t i = 0; i < bindings; ++i)
      b[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dli{};
    dli.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    dli.bindingCount = bindings;
    dli.pBindings = b.data();
    AIW_VK_CHECK(vkCreateDescriptorSetLayout(dev, &dli, nullptr, &set_layout_));
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
    VkPipelineLayoutCreateInfo pli{};
    pli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &set_layout_;
    pli.pushConstantRangeCount = push_bytes ? 1 : 0;
    pli.pPushConstantRanges = &range;
    AIW_VK_CHECK(vkCreatePipelineLayout(dev, &pli, nullptr, &layout_));
    std::vector<VkSpecializationMapEntry> entries;
    for (uint32_t i = 0; i < specialization.size(); ++i) entries.push_back({i, i * 4, 4});
    const VkSpecializationInfo spec{uint32_t(entries.size()), entries.data(), specialization.size() * 4,
                                    specialization.data()};
    VkComputePipelineCreateInfo cpi{};
    cpi.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    cpi.stage = {};
    cpi.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    cpi.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    cpi.stage.module = module_;
    cpi.stage.pName = "main";
    if (!specialization.empty()) cpi.stage.pSpecializationInfo = &spec;
    cpi.layout = layout_;
    AIW_VK_CHECK(vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &cpi, nullptr, &pipeline_));
  } catch (...) {
    destroy();
    throw;
  }
}

ComputePipeline::~ComputePipeline() { destroy(); }

void ComputePipeline::destroy() noexcept {
  VkDevice dev = ctx_.device();
  if (pipeline_) vkDestroyPipeline(dev, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(dev, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(dev, set_layout_, nullptr);
  if (module_) vkDestroyShaderModule(dev, module_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
  module_ = VK_NULL_HANDLE;
}

CommandRecorder::CommandRecorder(VulkanContext& ctx) : ctx_(ctx) {
  VkDevice dev = ctx.device();
  try {
    VkCommandBufferAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    ai.commandPool = ctx.command_pool();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    AIW_VK_CHECK(vkAllocateCommandBuffers(dev, &ai, &cb_));
    VkFenceCreateInfo fi{};
    fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    AIW_VK_CHECK(vkCreateFence(dev, &fi, nullptr, &fence_));
    if (ctx.info().timestamp_period_ns > 0) {
      VkQueryPoolCreateInfo qi{};
      qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
      qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
      qi.queryCount = kMaxTimestamps;
      AIW_VK_CHECK(vkCreateQueryPool(dev, &qi, nullptr, &queries_));
    }
    begin();
  } catch (...) {
    destroy();
    throw;
  }
}

CommandRecorder::~CommandRecorder() { destroy(); }

void CommandRecorder::destroy() noexcept {
  VkDevice dev = ctx_.device();
  for (VkDescriptorPool p : pools_) vkDestroyDescriptorPool(dev, p, nullptr);
  pools_.clear();
  if (queries_) vkDestroyQueryPool(dev, queries_, nullptr);
  if (fence_) vkDestroyFence(dev, fence_, nullptr);
  if (cb_) vkFreeCommandBuffers(dev, ctx_.command_pool(), 1, &cb_);
  queries_ = VK_NULL_HANDLE;
  fence_ = VK_NULL_HANDLE;
  cb_ = VK_NULL_HANDLE;
}

void CommandRecorder::begin() {
  VkCommandBufferBeginInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  AIW_VK_CHECK(vkBeginCommandBuffer(cb_, &bi));
  if (queries_) vkCmdResetQueryPool(cb_, queries_, 0, kMaxTimestamps);
  queries_used_ = 0;
  full_barrier(cb_);  // after whatever earlier submissions wrote
}

VkDescriptorSet CommandRecorder::allocate_set(VkDescriptorSetLayout layout) {
  VkDevice dev = ctx_.device();
  for (;; ++pool_in_use_) {
    if (pool_in_use_ == pools_.size()) {
      VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerPool * kMaxBindings};
      VkDescriptorPoolCreateInfo pi{};
      pi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
      pi.maxSets = kSetsPerPool;
      pi.poolSizeCount = 1;
      pi.pPoolSizes = &size;
      VkDescriptorPool pool = VK_NULL_HANDLE;
      AIW_VK_CHECK(vkCreateDescriptorPool(dev, &pi, nullptr, &pool));
      pools_.push_back(pool);
    }
    VkDescriptorSetAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    ai.descriptorPool = pools_[pool_in_use_];
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    const VkResult r = vkAllocateDescriptorSets(dev, &ai, &set);
    if (r == VK_SUCCESS) return set;
    if (r != VK_ERROR_OUT_OF_POOL_MEMORY && r != VK_ERROR_FRAGMENTED_POOL) AIW_VK_CHECK(r);
  }
}

void CommandRecorder::bind(const ComputePipeline& p, std::initializer_list<BufferRange> bindings, const void* push,
                           uint32_t push_bytes) {
  if (bindings.size() != p.binding_count())
    fail(ErrorKind::Internal, "shader " + p.name() + " takes " + std::to_string(p.binding_count()) +
                                  " buffers, given " + std::to_string(bindings.size()));
  if (push_bytes != p.push_constant_bytes())
    fail(ErrorKind::Internal, "shader " + p.name() + " takes " + std::to_string(p.push_constant_bytes()) +
                                  " bytes of push constants, given " + std::to_string(push_bytes));
  const DeviceInfo& info = ctx_.info();
  std::vector<VkDescriptorBufferInfo> infos;
  infos.reserve(bindings.size());
  for (const BufferRange& r : bindings) {
    const Buffer& b = *r.buffer;
    const uint64_t bytes = r.bytes ? r.bytes : b.size() - std::min(r.offset, b.size());
    if (r.offset + bytes > b.size() || bytes == 0)
      fail(ErrorKind::Internal, "shader " + p.name() + ": binding outside the buffer '" + b.name() + "'");
    if (bytes > info.max_storage_buffer_range)
      fail(ErrorKind::Device, "shader " + p.name() + ": the buffer '" + b.name() + "' binds " +
                                  std::to_string(bytes >> 20) +
                                  " MiB, more than the device's storage-buffer range of " +
                                  std::to_string(info.max_storage_buffer_range >> 20) + " MiB");
    if (info.min_storage_buffer_offset_alignment && r.offset % info.min_storage_buffer_offset_alignment != 0)
      fail(ErrorKind::Internal, "shader " + p.name() + ": misaligned binding offset into '" + b.name() + "'");
    infos.push_back({b.handle(), r.offset, bytes});
  }
  VkDescriptorSet set = allocate_set(p.set_layout());
  std::vector<VkWriteDescriptorSet> writes(infos.size());
  for (size_t i = 0; i < infos.size(); ++i) {
    writes[i] = {};
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = set;
    writes[i].dstBinding = uint32_t(i);
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(ctx_.device(), uint32_t(writes.size()), writes.data(), 0, nullptr);
  vkCmdBindPipeline(cb_, VK_PIPELINE_BIND_POINT_COMPUTE, p.handle());
  vkCmdBindDescriptorSets(cb_, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout(), 0, 1, &set, 0, nullptr);
  if (push_bytes) vkCmdPushConstants(cb_, p.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes, push);
}

void CommandRecorder::dispatch(const ComputePipeline& p, std::initializer_list<BufferRange> bindings, const void* push,
                               uint32_t push_bytes, uint64_t elements) {
  const DeviceInfo& info = ctx_.info();
  const uint64_t per_group = p.invocations_per_group();
  const uint64_t groups = (elements + per_group - 1) / per_group;
  if (groups == 0) return;
  const uint64_t max_x = info.max_workgroup_count[0];
  const uint64_t x = std::min(groups, max_x), y = (groups + x - 1) / x;
  if (y > info.max_workgroup_count[1])
    fail(ErrorKind::Device, "shader " + p.name() + ": " + std::to_string(elements) +
                                " elements need more workgroups than the device can launch at once");
  bind(p, bindings, push, push_bytes);
  last_groups_[0] = uint32_t(x);
  last_groups_[1] = uint32_t(y);
  vkCmdDispatch(cb_, uint32_t(x), uint32_t(y), 1);
}

void CommandRecorder::dispatch_indirect(const ComputePipeline& p, std::initializer_list<BufferRange> bindings,
                                        const void* push, uint32_t push_bytes, const Buffer& args, uint64_t offset) {
  if (offset % 4 != 0 || offset + 12 > args.size())
    fail(ErrorKind::Internal, "indirect dispatch arguments outside the buffer '" + args.name() + "'");
  bind(p, bindings, push, push_bytes);
  vkCmdDispatchIndirect(cb_, args.handle(), offset);
}

void CommandRecorder::fill(const Buffer& b, uint32_t value, uint64_t offset, uint64_t bytes) {
  const uint64_t n = bytes ? bytes : b.size() - offset;
  if (offset % 4 || n % 4 || offset + n > b.size())
    fail(ErrorKind::Internal, "fill outside or misaligned in the buffer '" + b.name() + "'");
  vkCmdFillBuffer(cb_, b.handle(), offset, n, value);
}

void CommandRecorder::copy(const Buffer& src, const Buffer& dst, uint64_t bytes, uint64_t src_offset,
                           uint64_t dst_offset) {
  if (src_offset + bytes > src.size() || dst_offset + bytes > dst.size())
    fail(ErrorKind::Internal, "copy outside the buffer '" + src.name() + "' or '" + dst.name() + "'");
  if (&src == &dst && src_offset < dst_offset + bytes && dst_offset < src_offset + bytes)
    fail(ErrorKind::Internal, "overlapping copy within the buffer '" + src.name() + "'");
  if (bytes == 0) return;
  const VkBufferCopy region{src_offset, dst_offset, bytes};
  vkCmdCopyBuffer(cb_, src.handle(), dst.handle(), 1, &region);
}

void CommandRecorder::barrier() {
  VkMemoryBarrier mb{};
  mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                     VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  vkCmdPipelineBarrier(
      cb_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1,
      &mb, 0, nullptr, 0, nullptr);
}

void CommandRecorder::timestamp() {
  if (!queries_) return;
  if (queries_used_ >= kMaxTimestamps) fail(ErrorKind::Internal, "too many timestamps in one submission");
  vkCmdWriteTimestamp(cb_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, queries_used_++);
}

void CommandRecorder::submit_and_wait() {
  VkDevice dev = ctx_.device();
  full_barrier(cb_);  // everything visible to the host and to later submissions
  AIW_VK_CHECK(vkEndCommandBuffer(cb_));
  VkSubmitInfo si{};
  si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cb_;
  AIW_VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &si, fence_));
  AIW_VK_CHECK(vkWaitForFences(dev, 1, &fence_, VK_TRUE, UINT64_MAX));
  AIW_VK_CHECK(vkResetFences(dev, 1, &fence_));
  elapsed_ms_ = 0;
  if (queries_ && queries_used_ >= 2) {
    std::vector<uint64_t> t(queries_used_);
    AIW_VK_CHECK(vkGetQueryPoolResults(dev, queries_, 0, queries_used_, t.size() * 8, t.data(), 8,
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    elapsed_ms_ = double(t.back() - t.front()) * ctx_.info().timestamp_period_ns * 1e-6;
  }
  for (VkDescriptorPool p : pools_) AIW_VK_CHECK(vkResetDescriptorPool(dev, p, 0));
  pool_in_use_ = 0;
  AIW_VK_CHECK(vkResetCommandBuffer(cb_, 0));
  begin();
}

}  // namespace aiw
