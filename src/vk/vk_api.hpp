// The Vulkan API as aiw calls it: <vulkan/vulkan.h> without prototypes (VK_NO_PROTOTYPES, set for the
// whole project) and one global function pointer per Vulkan command aiw uses, with the command's own
// name, so that code calls vkCreateBuffer(...) as usual. aiw does not link the Vulkan loader:
// load_vulkan_loader() opens it at run time (dlopen of $AIW_VULKAN_LIBRARY, default libvulkan.so.1),
// so the CPU path runs on a machine that has no Vulkan at all, and a missing loader is a clear
// Error(Device) instead of a program that cannot start.
//
// Every file that calls Vulkan includes this header, never <vulkan/vulkan.h> directly.
#pragma once
#ifndef VK_NO_PROTOTYPES
#define VK_NO_PROTOTYPES
#endif
#include <vulkan/vulkan.h>

#include <string>

// The two command lists are packed by hand (clang-format 14 folds X-macro lists badly).
// clang-format off
// The commands loaded before an instance exists (vkGetInstanceProcAddr(nullptr, ...)).
#define AIW_VK_GLOBAL_COMMANDS(X) \
  X(vkCreateInstance)             \
  X(vkEnumerateInstanceExtensionProperties) \
  X(vkEnumerateInstanceLayerProperties)

// The commands loaded from an instance (instance and device level, through the loader's dispatch).
#define AIW_VK_INSTANCE_COMMANDS(X)                                                                        \
  X(vkAllocateCommandBuffers) X(vkAllocateDescriptorSets) X(vkAllocateMemory) X(vkBeginCommandBuffer)       \
  X(vkBindBufferMemory) X(vkBindImageMemory) X(vkCmdBeginRenderPass) X(vkCmdBindDescriptorSets)             \
  X(vkCmdBindPipeline) X(vkCmdCopyBuffer) X(vkCmdCopyImageToBuffer) X(vkCmdDispatch) X(vkCmdDispatchIndirect) \
  X(vkCmdDraw) X(vkCmdEndRenderPass) X(vkCmdFillBuffer) X(vkCmdPipelineBarrier) X(vkCmdPushConstants)       \
  X(vkCmdResetQueryPool) X(vkCmdWriteTimestamp) X(vkCreateBuffer) X(vkCreateCommandPool)                    \
  X(vkCreateComputePipelines) X(vkCreateDescriptorPool) X(vkCreateDescriptorSetLayout) X(vkCreateDevice)    \
  X(vkCreateFence) X(vkCreateFramebuffer) X(vkCreateGraphicsPipelines) X(vkCreateImage) X(vkCreateImageView) \
  X(vkCreatePipelineLayout) X(vkCreateQueryPool) X(vkCreateRenderPass) X(vkCreateShaderModule)              \
  X(vkDestroyBuffer) X(vkDestroyCommandPool) X(vkDestroyDescriptorPool) X(vkDestroyDescriptorSetLayout)     \
  X(vkDestroyDevice) X(vkDestroyFence) X(vkDestroyFramebuffer) X(vkDestroyImage) X(vkDestroyImageView)      \
  X(vkDestroyInstance) X(vkDestroyPipeline) X(vkDestroyPipelineLayout) X(vkDestroyQueryPool)                \
  X(vkDestroyRenderPass) X(vkDestroyShaderModule) X(vkDeviceWaitIdle) X(vkEndCommandBuffer)                 \
  X(vkEnumeratePhysicalDevices) X(vkFreeCommandBuffers) X(vkFreeMemory) X(vkGetBufferMemoryRequirements)    \
  X(vkGetDeviceQueue) X(vkGetImageMemoryRequirements) X(vkGetPhysicalDeviceFeatures)                        \
  X(vkGetPhysicalDeviceMemoryProperties) X(vkGetPhysicalDeviceProperties) X(vkGetPhysicalDeviceProperties2) \
  X(vkGetPhysicalDeviceQueueFamilyProperties) X(vkGetQueryPoolResults) X(vkMapMemory) X(vkQueueSubmit)      \
  X(vkResetCommandBuffer) X(vkResetDescriptorPool) X(vkResetFences) X(vkUnmapMemory)                        \
  X(vkUpdateDescriptorSets) X(vkWaitForFences)
// clang-format on

#define AIW_VK_DECLARE(name) extern PFN_##name name;
extern PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr;
AIW_VK_GLOBAL_COMMANDS(AIW_VK_DECLARE)
AIW_VK_INSTANCE_COMMANDS(AIW_VK_DECLARE)
#undef AIW_VK_DECLARE

namespace aiw {

// Opens the Vulkan loader and loads the global commands, once per process; later calls return the
// first answer. False (with `why`: the library tried, dlerror, and how to install it) when it cannot.
bool load_vulkan_loader(std::string* why = nullptr);
// Loads the instance commands from `instance` (the first instance of the process; the loader's
// dispatch serves every instance and device). Throws Error(Device) naming a command it lacks.
void load_vulkan_instance_commands(VkInstance instance);

}  // namespace aiw
