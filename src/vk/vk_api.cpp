// The run-time Vulkan loader (see vk_api.hpp).
#include "vk/vk_api.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>

#include "core/error.hpp"

#define AIW_VK_DEFINE(name) PFN_##name name = nullptr;
PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;
AIW_VK_GLOBAL_COMMANDS(AIW_VK_DEFINE)
AIW_VK_INSTANCE_COMMANDS(AIW_VK_DEFINE)
#undef AIW_VK_DEFINE

namespace aiw {

bool load_vulkan_loader(std::string* why) {
  static std::string error;
  static const bool loaded = [] {
    const char* env = std::getenv("AIW_VULKAN_LIBRARY");
    const std::string lib = env && *env ? env : "libvulkan.so.1";
    void* handle = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept open for the life of the process
    if (!handle) {
      const char* e = dlerror();
      error = "the Vulkan loader " + lib + " cannot be opened (" + (e ? e : "unknown error") +
              "); install it (apt-get install libvulkan1) or point AIW_VULKAN_LIBRARY at it";
      return false;
    }
    vkGetInstanceProcAddr = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(handle, "vkGetInstanceProcAddr"));
    if (!vkGetInstanceProcAddr) {
      error = lib + " is not a Vulkan loader: it has no vkGetInstanceProcAddr";
      return false;
    }
#define AIW_VK_LOAD_GLOBAL(name) name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(nullptr, #name));
    AIW_VK_GLOBAL_COMMANDS(AIW_VK_LOAD_GLOBAL)
#undef AIW_VK_LOAD_GLOBAL
    if (!vkCreateInstance || !vkEnumerateInstanceExtensionProperties || !vkEnumerateInstanceLayerProperties) {
      error = lib + " lacks the Vulkan 1.0 global commands";
      return false;
    }
    return true;
  }();
  if (why) *why = error;
  return loaded;
}

void load_vulkan_instance_commands(VkInstance instance) {
  static std::once_flag once;
  static std::string missing;
  std::call_once(once, [instance] {
#define AIW_VK_LOAD(name)                                                      \
  name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(instance, #name)); \
  if (!name && missing.empty()) missing = #name;
    AIW_VK_INSTANCE_COMMANDS(AIW_VK_LOAD)
#undef AIW_VK_LOAD
  });
  if (!missing.empty())
    fail(ErrorKind::Device, "the Vulkan loader offers no " + missing + " (aiw needs Vulkan 1.2); update libvulkan1");
}

}  // namespace aiw
