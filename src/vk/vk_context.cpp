// VulkanContext: instance, device choice, compute queue, validation messages, pipeline cache.
#include "vk/vk_context.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <tuple>

#include "core/error.hpp"
#include "vk/vk_check.hpp"
#include "vk/vk_pipeline.hpp"

namespace aiw {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char* type_name(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

int type_rank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

bool has_layer(const char* name) {
  uint32_t n = 0;
  if (vkEnumerateInstanceLayerProperties(&n, nullptr) != VK_SUCCESS) return false;
  std::vector<VkLayerProperties> layers(n);
  if (vkEnumerateInstanceLayerProperties(&n, layers.data()) < 0) return false;
  for (const auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

bool has_instance_extension(const char* layer, const char* name) {
  uint32_t n = 0;
  if (vkEnumerateInstanceExtensionProperties(layer, &n, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> ext(n);
  if (vkEnumerateInstanceExtensionProperties(layer, &n, ext.data()) < 0) return false;
  for (const auto& e : ext)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  static_cast<VulkanContext*>(user)->on_message(severity, data && data->pMessage ? data->pMessage : "(no text)");
  return VK_FALSE;
}

// A compute queue family of `dev`, preferring one with timestamps; -1 if none.
int compute_family(VkPhysicalDevice dev) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(dev, &n, nullptr);
  std::vector<VkQueueFamilyProperties> fam(n);
  vkGetPhysicalDeviceQueueFamilyProperties(dev, &n, fam.data());
  int best = -1;
  for (uint32_t i = 0; i < n; ++i) {
    if (!(fam[i].queueFlags & VK_QUEUE_COMPUTE_BIT) || fam[i].queueCount == 0) continue;
    if (best < 0 || (fam[best].timestampValidBits == 0 && fam[i].timestampValidBits > 0)) best = int(i);
  }
  return best;
}

}  // namespace

void full_barrier(VkCommandBuffer cb) {
  VkMemoryBarrier mb{};
  mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  mb.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT | VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                       VK_PIPELINE_STAGE_ALL_COMMANDS_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                       nullptr);
}

std::string vulkan_install_hint() {
  return "install a Vulkan driver; without a GPU use Mesa's lavapipe: apt-get install mesa-vulkan-drivers "
         "libvulkan1 (and vulkan-validationlayers for the tests), then select it with "
         "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json "
         "VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";
}

std::string DeviceInfo::summary() const {
  std::ostringstream s;
  s << name << " (" << type << "), driver " << driver << ", Vulkan " << VK_API_VERSION_MAJOR(api_version) << "."
    << VK_API_VERSION_MINOR(api_version) << "." << VK_API_VERSION_PATCH(api_version) << "\n"
    << "  maxStorageBufferRange " << (max_storage_buffer_range >> 20) << " MiB, maxMemoryAllocationSize "
    << (max_memory_allocation_size >> 20) << " MiB\n"
    << "  maxComputeWorkGroupCount " << max_workgroup_count[0] << " x " << max_workgroup_count[1] << " x "
    << max_workgroup_count[2] << ", size " << max_workgroup_size[0] << " x " << max_workgroup_size[1] << " x "
    << max_workgroup_size[2] << ", invocations " << max_workgroup_invocations << "\n"
    << "  shared memory " << max_shared_memory << " B, push constants " << max_push_constants << " B, subgroup size "
    << subgroup_size << ", timestamp period " << timestamp_period_ns << " ns\n";
  for (size_t i = 0; i < heaps.size(); ++i)
    s << "  heap " << i << ": " << (heaps[i].size >> 20) << " MiB" << (heaps[i].device_local ? " device-local" : "")
      << "\n";
  return s.str();
}

namespace {

// The messenger that reports validation messages to debug_callback (user data: the context).
VkDebugUtilsMessengerCreateInfoEXT messenger_create_info(void* user_data) {
  VkDebugUtilsMessengerCreateInfoEXT info{};
  info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  info.pfnUserCallback = debug_callback;
  info.pUserData = user_data;
  return info;
}

// A Vulkan 1.2 instance; with `validation` the Khronos layer (and its synchronization validation where
// offered), its messages going to `messenger_info` from the start.
VkInstance create_instance(bool validation, VkDebugUtilsMessengerCreateInfoEXT& messenger_info) {
  std::vector<const char*> layers, extensions;
  if (validation) {
    if (!has_layer(kValidationLayer))
      fail(ErrorKind::Device, std::string("the Vulkan validation layer ") + kValidationLayer +
                                  " is not installed (apt-get install vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  const bool features_ext =
      validation && has_instance_extension(kValidationLayer, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
  if (features_ext) extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "aiw";
  app.apiVersion = VK_API_VERSION_1_2;
  const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{};
  features.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT;
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;
  if (features_ext) messenger_info.pNext = &features;
  VkInstanceCreateInfo ici{};
  ici.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = uint32_t(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  ici.enabledExtensionCount = uint32_t(extensions.size());
  ici.ppEnabledExtensionNames = extensions.data();
  if (validation) ici.pNext = &messenger_info;
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&ici, nullptr, &instance);
  messenger_info.pNext = nullptr;
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    fail(ErrorKind::Device, "no Vulkan driver could be loaded (" + vk_result_name(r) + "); " + vulkan_install_hint());
  AIW_VK_CHECK(r);
  return instance;
}

// The best-ranked Vulkan 1.2 device with a compute queue whose name contains `wanted` (any when empty);
// throws Error(Device) naming the devices seen when there is none.
std::pair<VkPhysicalDevice, uint32_t> choose_device(VkInstance instance, const std::string& wanted) {
  uint32_t n = 0;
  AIW_VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
  std::vector<VkPhysicalDevice> devices(n);
  AIW_VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, devices.data()));
  std::string seen;
  int best_rank = -1;
  std::pair<VkPhysicalDevice, uint32_t> best{VK_NULL_HANDLE, 0};
  for (VkPhysicalDevice d : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    seen += std::string(seen.empty() ? "" : ", ") + "'" + p.deviceName + "' (" + type_name(p.deviceType) + ")";
    if (!wanted.empty() && lower(p.deviceName).find(lower(wanted)) == std::string::npos) continue;
    if (p.apiVersion < VK_API_VERSION_1_2) continue;
    const int fam = compute_family(d);
    if (fam < 0) continue;
    if (type_rank(p.deviceType) > best_rank) {
      best_rank = type_rank(p.deviceType);
      best = {d, uint32_t(fam)};
    }
  }
  if (!best.first) {
    if (devices.empty()) fail(ErrorKind::Device, "Vulkan found no device; " + vulkan_install_hint());
    fail(ErrorKind::Device, "no Vulkan 1.2 device with a compute queue" +
                                (wanted.empty() ? std::string() : " whose name contains '" + wanted + "'") + " among " +
                                seen + (wanted.empty() ? "; " + vulkan_install_hint() : ""));
  }
  return best;
}

// What we rely on: names, limits, heaps (`memory` filled too).
DeviceInfo device_info(VkPhysicalDevice physical, uint32_t queue_family, VkPhysicalDeviceMemoryProperties& memory) {
  DeviceInfo info;
  VkPhysicalDeviceDriverProperties driver{};
  driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
  VkPhysicalDeviceSubgroupProperties subgroup{};
  subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
  VkPhysicalDeviceMaintenance3Properties m3{};
  m3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
  VkPhysicalDeviceProperties2 props{};
  props.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  props.pNext = &driver;
  driver.pNext = &subgroup;
  subgroup.pNext = &m3;
  vkGetPhysicalDeviceProperties2(physical, &props);
  const VkPhysicalDeviceLimits& L = props.properties.limits;
  info.name = props.properties.deviceName;
  info.type = type_name(props.properties.deviceType);
  info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
  info.api_version = props.properties.apiVersion;
  info.max_storage_buffer_range = L.maxStorageBufferRange;
  info.max_memory_allocation_size = m3.maxMemoryAllocationSize;
  info.min_storage_buffer_offset_alignment = L.minStorageBufferOffsetAlignment;
  for (int i = 0; i < 3; ++i) {
    info.max_workgroup_count[i] = L.maxComputeWorkGroupCount[i];
    info.max_workgroup_size[i] = L.maxComputeWorkGroupSize[i];
  }
  info.max_workgroup_invocations = L.maxComputeWorkGroupInvocations;
  info.max_shared_memory = L.maxComputeSharedMemorySize;
  info.max_push_constants = L.maxPushConstantsSize;
  info.subgroup_size = subgroup.subgroupSize;
  uint32_t nf = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &nf, nullptr);
  std::vector<VkQueueFamilyProperties> fam(nf);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &nf, fam.data());
  info.timestamp_period_ns = fam[queue_family].timestampValidBits > 0 ? double(L.timestampPeriod) : 0.0;
  vkGetPhysicalDeviceMemoryProperties(physical, &memory);
  for (uint32_t i = 0; i < memory.memoryHeapCount; ++i)
    info.heaps.push_back(
        {memory.memoryHeaps[i].size, (memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) != 0});
  return info;
}

// The logical device with one queue of `queue_family`, and the features the kernels use where the device
// has them: 64-bit integers (exact lattice arithmetic of the voxelizer) and 64-bit floats (the weights of
// Eq. 2, computed exactly as the CPU does), recorded in `info`.
VkDevice create_device(VkPhysicalDevice physical, uint32_t queue_family, DeviceInfo& info) {
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{};
  qci.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  qci.queueFamilyIndex = queue_family;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkPhysicalDeviceFeatures supported{};
  vkGetPhysicalDeviceFeatures(physical, &supported);
  VkPhysicalDeviceFeatures enabled{};
  enabled.shaderInt64 = supported.shaderInt64;
  enabled.shaderFloat64 = supported.shaderFloat64;
  info.shader_int64 = supported.shaderInt64 == VK_TRUE;
  info.shader_float64 = supported.shaderFloat64 == VK_TRUE;
  VkDeviceCreateInfo dci{};
  dci.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.pEnabledFeatures = &enabled;
  VkDevice device = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkCreateDevice(physical, &dci, nullptr, &device));
  return device;
}

}  // namespace

VulkanContext::VulkanContext(const ContextOptions& options) : force_staging_(options.force_staging) {
  try {
    std::string no_loader;
    if (!load_vulkan_loader(&no_loader)) fail(ErrorKind::Device, no_loader);
    const bool validation = options.validation;
    VkDebugUtilsMessengerCreateInfoEXT messenger_info = messenger_create_info(this);
    instance_ = create_instance(validation, messenger_info);
    load_vulkan_instance_commands(instance_);
    if (validation) {
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
      if (!create) fail(ErrorKind::Device, "the validation layer offers no VK_EXT_debug_utils");
      AIW_VK_CHECK(create(instance_, &messenger_info, nullptr, &messenger_));
    }
    std::string wanted = options.device_name;
    if (wanted.empty())
      if (const char* env = std::getenv("AIW_VK_DEVICE")) wanted = env;
    std::tie(physical_, queue_family_) = choose_device(instance_, wanted);
    info_ = device_info(physical_, queue_family_, memory_);
    device_ = create_device(physical_, queue_family_, info_);
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
    VkCommandPoolCreateInfo pci{};
    pci.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = queue_family_;
    AIW_VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &command_pool_));
  } catch (...) {
    destroy();
    throw;
  }
}

VulkanContext::~VulkanContext() { destroy(); }

void VulkanContext::destroy() {
  if (device_) vkDeviceWaitIdle(device_);
  pipelines_.clear();  // before the device they were made on
  if (command_pool_) vkDestroyCommandPool(device_, command_pool_, nullptr);
  if (device_) vkDestroyDevice(device_, nullptr);
  if (messenger_) {
    auto destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy_messenger) destroy_messenger(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  command_pool_ = VK_NULL_HANDLE;
  device_ = VK_NULL_HANDLE;
  messenger_ = VK_NULL_HANDLE;
  instance_ = VK_NULL_HANDLE;
}

void VulkanContext::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, const char* text) {
  std::lock_guard<std::mutex> lock(message_mutex_);
  const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  ++(error ? errors_ : warnings_);
  if (messages_.size() < 100) messages_.push_back(std::string(error ? "error: " : "warning: ") + text);
}

uint32_t VulkanContext::validation_warnings() const {
  std::lock_guard<std::mutex> lock(message_mutex_);
  return warnings_;
}
uint32_t VulkanContext::validation_errors() const {
  std::lock_guard<std::mutex> lock(message_mutex_);
  return errors_;
}
std::vector<std::string> VulkanContext::validation_messages() const {
  std::lock_guard<std::mutex> lock(message_mutex_);
  return messages_;
}
void VulkanContext::clear_validation_messages() {
  std::lock_guard<std::mutex> lock(message_mutex_);
  warnings_ = errors_ = 0;
  messages_.clear();
}

const ComputePipeline& VulkanContext::pipeline(const ShaderCode& code, uint32_t bindings, uint32_t push_constant_bytes,
                                               const std::vector<uint32_t>& specialization) {
  std::string key(code.name);
  for (uint32_t v : specialization) key.append("/").append(std::to_string(v));
  auto it = pipelines_.find(key);
  if (it == pipelines_.end())
    it =
        pipelines_
            .emplace(key, std::make_unique<ComputePipeline>(*this, code, bindings, push_constant_bytes, specialization))
            .first;
  const ComputePipeline& p = *it->second;
  if (p.binding_count() != bindings || p.push_constant_bytes() != push_constant_bytes)
    fail(ErrorKind::Internal, std::string("pipeline ") + code.name + " requested with a different layout");
  return p;
}

void VulkanContext::run_once(const std::function<void(VkCommandBuffer)>& record) {
  VkCommandBufferAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  ai.commandPool = command_pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cb = VK_NULL_HANDLE;
  AIW_VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cb));
  VkFence fence = VK_NULL_HANDLE;
  try {
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    AIW_VK_CHECK(vkBeginCommandBuffer(cb, &bi));
    full_barrier(cb);  // order after whatever an earlier submission wrote
    record(cb);
    full_barrier(cb);  // and make everything visible to the host and to later submissions
    AIW_VK_CHECK(vkEndCommandBuffer(cb));
    VkFenceCreateInfo fi{};
    fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    AIW_VK_CHECK(vkCreateFence(device_, &fi, nullptr, &fence));
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cb;
    AIW_VK_CHECK(vkQueueSubmit(queue_, 1, &si, fence));
    AIW_VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
  } catch (...) {
    if (fence) vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, command_pool_, 1, &cb);
    throw;
  }
  vkDestroyFence(device_, fence, nullptr);
  vkFreeCommandBuffers(device_, command_pool_, 1, &cb);
}

bool vulkan_available(std::string* reason) {
  static const std::pair<bool, std::string> answer = []() -> std::pair<bool, std::string> {
    try {
      VulkanContext ctx;
      return {true, ctx.info().name};
    } catch (const std::exception& e) {
      return {false, e.what()};
    } catch (...) {
      return {false, "unknown error while opening Vulkan"};
    }
  }();
  if (reason) *reason = answer.second;
  return answer.first;
}

void VulkanContext::track_allocation(int64_t delta) {
  const uint64_t now = allocated_.fetch_add(uint64_t(delta)) + uint64_t(delta);
  uint64_t peak = peak_allocated_.load();
  while (now > peak && !peak_allocated_.compare_exchange_weak(peak, now)) {}
}

}  // namespace aiw
