// VulkanContext: the Vulkan instance, the chosen physical device, its logical device and compute
// queue, and what the GPU code relies on about them (DeviceInfo).
//
// Device choice: any device with a compute queue and Vulkan 1.2 qualifies (lavapipe, the CI device,
// is VK_PHYSICAL_DEVICE_TYPE_CPU); among them discrete > integrated > virtual > CPU > other, first
// in enumeration order on a tie. ContextOptions::device_name, or else the environment variable
// AIW_VK_DEVICE, restricts the choice to devices whose name contains it (case-insensitive).
//
// With ContextOptions::validation the Khronos validation layer (with synchronization validation) and
// a debug-utils messenger are enabled; every warning or error the layer or the loader reports is
// counted and kept (validation_messages), so tests can fail on any of them.
//
// A context owns the compute pipelines built on it (pipeline(): built once, then cached by shader
// name) and is used from one thread at a time. Not copyable or movable: buffers and pipelines keep a
// reference to it and must be destroyed before it.
#pragma once
#include "vk/vk_api.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace aiw {

class ComputePipeline;

// SPIR-V embedded at build time (shaders/*.comp -> <build>/shaders/<name>.h).
struct ShaderCode {
  const char* name;
  const uint32_t* words;
  size_t bytes;
};

struct ContextOptions {
  bool validation = false;     // Khronos validation layer + messenger; messages are counted (see below)
  std::string device_name;     // substring of the device name; empty: $AIW_VK_DEVICE, or the best device
  bool force_staging = false;  // copy through staging buffers even where device memory is host-visible (tests)
};

struct MemoryHeapInfo {
  uint64_t size = 0;
  bool device_local = false;
};

struct DeviceInfo {
  std::string name;
  std::string type;    // "discrete GPU", "integrated GPU", "virtual GPU", "CPU", "other"
  std::string driver;  // driver name and info (VkPhysicalDeviceDriverProperties)
  uint32_t api_version = 0;
  uint64_t max_storage_buffer_range = 0;
  uint64_t max_memory_allocation_size = 0;
  uint64_t min_storage_buffer_offset_alignment = 0;
  uint32_t max_workgroup_count[3] = {0, 0, 0};
  uint32_t max_workgroup_size[3] = {0, 0, 0};
  uint32_t max_workgroup_invocations = 0;
  uint32_t max_shared_memory = 0;
  uint32_t max_push_constants = 0;
  uint32_t subgroup_size = 0;
  double timestamp_period_ns = 0;  // 0: the queue has no timestamps
  bool shader_int64 = false;       // enabled at device creation when supported
  bool shader_float64 = false;     // enabled at device creation when supported
  std::vector<MemoryHeapInfo> heaps;

  std::string summary() const;  // several lines, for logs and test output
};

class VulkanContext {
 public:
  // Throws aiw::Error(Device) when there is no loader/driver, no suitable device, or (with
  // validation) the validation layer is not installed.
  explicit VulkanContext(const ContextOptions& options = {});
  ~VulkanContext();
  VulkanContext(const VulkanContext&) = delete;
  VulkanContext& operator=(const VulkanContext&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  VkCommandPool command_pool() const { return command_pool_; }
  const DeviceInfo& info() const { return info_; }
  bool force_staging() const { return force_staging_; }
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_; }

  // Validation messages of severity warning or error since creation (or the last clear).
  uint32_t validation_warnings() const;
  uint32_t validation_errors() const;
  std::vector<std::string> validation_messages() const;  // the first 100, "warning: ..." / "error: ..."
  void clear_validation_messages();

  // The compute pipeline of `code` with these specialization constants (constant_id i = value i),
  // built on first use and cached by code.name and the constants.
  const ComputePipeline& pipeline(const ShaderCode& code, uint32_t bindings, uint32_t push_constant_bytes,
                                  const std::vector<uint32_t>& specialization = {});

  // Device memory held by Buffers: every allocation and free is counted; peak since creation or reset.
  void track_allocation(int64_t delta_bytes);
  uint64_t allocated_bytes() const { return allocated_.load(); }
  uint64_t peak_allocated_bytes() const { return peak_allocated_.load(); }
  void reset_peak_allocated() { peak_allocated_.store(allocated_.load()); }

  // Records one command buffer with `record`, submits it and waits for it.
  void run_once(const std::function<void(VkCommandBuffer)>& record);

  // Called by the debug messenger.
  void on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, const char* text);

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceInfo info_;
  bool force_staging_ = false;
  std::map<std::string, std::unique_ptr<ComputePipeline>> pipelines_;

  std::atomic<uint64_t> allocated_{0}, peak_allocated_{0};
  mutable std::mutex message_mutex_;
  uint32_t warnings_ = 0, errors_ = 0;
  std::vector<std::string> messages_;

  void destroy();
};

// Whether a Vulkan device with a compute queue can be opened; never throws. When it cannot, `reason`
// (if given) says why and how to get one (lavapipe). The answer is computed once per process.
bool vulkan_available(std::string* reason = nullptr);

// A memory barrier from every earlier command to every later one (all writes -> all reads/writes,
// host included).
void full_barrier(VkCommandBuffer cb);

// The hint printed when there is no device: how to install and select lavapipe.
std::string vulkan_install_hint();

}  // namespace aiw
