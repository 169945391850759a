// Buffer: allocation with a clear out-of-memory message, staging upload/download, moves.
#include "vk/vk_buffer.hpp"

#include <cstring>
#include <utility>

#include "core/error.hpp"
#include "vk/vk_check.hpp"
#include "vk/vk_context.hpp"

namespace aiw {
namespace {

std::string mib(uint64_t bytes) {
  const double m = double(bytes) / (1024.0 * 1024.0);
  char buf[64];
  std::snprintf(buf, sizeof buf, m < 10 ? "%.2f MiB" : "%.0f MiB", m);
  return buf;
}

}  // namespace

int find_memory_type(const VkPhysicalDeviceMemoryProperties& mp, uint32_t bits, VkMemoryPropertyFlags required,
                     VkMemoryPropertyFlags preferred) {
  int best = -1;
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i) {
    if (!(bits & (1u << i))) continue;
    const VkMemoryPropertyFlags f = mp.memoryTypes[i].propertyFlags;
    if ((f & required) != required) continue;
    if (best < 0 || ((f & preferred) == preferred && (mp.memoryTypes[best].propertyFlags & preferred) != preferred))
      best = int(i);
  }
  return best;
}

Buffer::Buffer(VulkanContext& ctx, uint64_t bytes, MemoryUse use, const std::string& name)
    : ctx_(&ctx), size_(bytes), use_(use), name_(name) {
  if (bytes == 0) fail(ErrorKind::Internal, "buffer '" + name + "' of 0 bytes");
  const DeviceInfo& info = ctx.info();
  if (info.max_memory_allocation_size && bytes > info.max_memory_allocation_size)
    fail(ErrorKind::Device, "the GPU buffer '" + name + "' needs " + mib(bytes) +
                                ", more than the device allows in one allocation (" +
                                mib(info.max_memory_allocation_size) + "); lower the resolution");
  VkBufferCreateInfo bci{};
  bci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  bci.size = bytes;
  bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
              VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
  bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkDevice dev = ctx.device();
  AIW_VK_CHECK(vkCreateBuffer(dev, &bci, nullptr, &buffer_));
  try {
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(dev, buffer_, &req);
    const auto& mp = ctx.memory_properties();
    const int type = use == MemoryUse::DeviceLocal
                         ? find_memory_type(mp, req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)
                         : find_memory_type(mp, req.memoryTypeBits,
                                            VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                            VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    if (type < 0) fail(ErrorKind::Device, "no Vulkan memory type fits the GPU buffer '" + name + "'");
    const VkMemoryHeap& heap = mp.memoryHeaps[mp.memoryTypes[type].heapIndex];
    auto out_of_memory = [&](const std::string& why) {
      fail(ErrorKind::Device, "the GPU buffer '" + name + "' needs " + mib(req.size) + " but " + why + " (heap " +
                                  std::to_string(mp.memoryTypes[type].heapIndex) + " has " + mib(heap.size) +
                                  " in all); lower the resolution or the number of bones per pass");
    };
    if (req.size > heap.size) out_of_memory("that is more than the heap");
    VkMemoryAllocateInfo mai{};
    mai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = uint32_t(type);
    const VkResult r = vkAllocateMemory(dev, &mai, nullptr, &memory_);
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
      out_of_memory("the allocation failed with " + vk_result_name(r));
    AIW_VK_CHECK(r);
    allocated_ = req.size;
    ctx.track_allocation(int64_t(allocated_));
    AIW_VK_CHECK(vkBindBufferMemory(dev, buffer_, memory_, 0));
    const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    const bool mappable = (mp.memoryTypes[type].propertyFlags & host) == host;
    if (use == MemoryUse::HostVisible || (mappable && !ctx.force_staging()))
      AIW_VK_CHECK(vkMapMemory(dev, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
    // Reading uncached device memory from the host (a discrete GPU's BAR) is slow: stage those reads.
    cached_ = (mp.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_CACHED_BIT) != 0;
  } catch (...) {
    release();
    throw;
  }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& o) noexcept
    : ctx_(o.ctx_), buffer_(o.buffer_), memory_(o.memory_), size_(o.size_), use_(o.use_), mapped_(o.mapped_),
      cached_(o.cached_), allocated_(o.allocated_), name_(std::move(o.name_)) {
  o.allocated_ = 0;
  o.buffer_ = VK_NULL_HANDLE;
  o.memory_ = VK_NULL_HANDLE;
  o.mapped_ = nullptr;
  o.size_ = 0;
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    release();
    ctx_ = o.ctx_;
    buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    size_ = std::exchange(o.size_, 0);
    use_ = o.use_;
    mapped_ = std::exchange(o.mapped_, nullptr);
    cached_ = o.cached_;
    allocated_ = std::exchange(o.allocated_, 0);
    name_ = std::move(o.name_);
  }
  return *this;
}

void Buffer::release() noexcept {
  if (!ctx_) return;
  VkDevice dev = ctx_->device();
  if (mapped_) vkUnmapMemory(dev, memory_);
  if (buffer_) vkDestroyBuffer(dev, buffer_, nullptr);
  if (memory_) vkFreeMemory(dev, memory_, nullptr);
  if (allocated_) ctx_->track_allocation(-int64_t(allocated_));
  allocated_ = 0;
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
}

void Buffer::check_range(uint64_t bytes, uint64_t offset, const char* what) const {
  if (!buffer_ || offset > size_ || bytes > size_ - offset)
    fail(ErrorKind::Internal, std::string(what) + " of " + std::to_string(bytes) + " bytes at " +
                                  std::to_string(offset) + " outside the GPU buffer '" + name_ + "' of " +
                                  std::to_string(size_) + " bytes");
}

void Buffer::upload(const void* data, uint64_t bytes, uint64_t offset) {
  check_range(bytes, offset, "upload");
  if (bytes == 0) return;
  if (mapped_) {
    std::memcpy(static_cast<char*>(mapped_) + offset, data, bytes);
    return;
  }
  Buffer staging(*ctx_, bytes, MemoryUse::HostVisible, name_ + " (upload staging)");
  std::memcpy(staging.mapped(), data, bytes);
  ctx_->run_once([&](VkCommandBuffer cb) {
    VkBufferCopy region{0, offset, bytes};
    vkCmdCopyBuffer(cb, staging.handle(), buffer_, 1, &region);
  });
}

void Buffer::download(void* data, uint64_t bytes, uint64_t offset) const {
  check_range(bytes, offset, "download");
  if (bytes == 0) return;
  if (mapped_ && (cached_ || use_ == MemoryUse::HostVisible)) {
    std::memcpy(data, static_cast<const char*>(mapped_) + offset, bytes);
    return;
  }
  Buffer staging(*ctx_, bytes, MemoryUse::HostVisible, name_ + " (download staging)");
  ctx_->run_once([&](VkCommandBuffer cb) {
    VkBufferCopy region{offset, 0, bytes};
    vkCmdCopyBuffer(cb, buffer_, staging.handle(), 1, &region);
    VkMemoryBarrier mb{};
    mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                         nullptr);
  });
  std::memcpy(data, staging.mapped(), bytes);
}

}  // namespace aiw
