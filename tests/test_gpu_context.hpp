// The Vulkan context shared by the [gpu] tests: one per test binary, validation layers on.
//
// When neither VK_DRIVER_FILES nor VK_ICD_FILENAMES is set and Mesa's lavapipe is installed, the
// tests select lavapipe (the CI device). Without a usable device (or without the validation layer)
// gpu_test_context() FAILs with a hint on how to install lavapipe, unless AIW_ALLOW_NO_VULKAN=1, in
// which case it WARNs and returns nullptr and the test returns early (Catch2 v2 has no SKIP).
// check_validation_clean() fails the test when the validation layer reported anything.
#pragma once
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "vk/vk_context.hpp"

namespace aiw::test {

inline VulkanContext* gpu_test_context() {
  static std::string error;
  static std::unique_ptr<VulkanContext> ctx = []() -> std::unique_ptr<VulkanContext> {
    const char* lvp = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";
    if (!std::getenv("VK_DRIVER_FILES") && !std::getenv("VK_ICD_FILENAMES") && std::filesystem::exists(lvp)) {
      ::setenv("VK_DRIVER_FILES", lvp, 1);
      ::setenv("VK_ICD_FILENAMES", lvp, 1);
    }
    try {
      ContextOptions opt;
      opt.validation = true;
      return std::make_unique<VulkanContext>(opt);
    } catch (const std::exception& e) {
      error = e.what();
      return nullptr;
    }
  }();
  if (ctx) {
    ctx->clear_validation_messages();
    return ctx.get();
  }
  const char* allow = std::getenv("AIW_ALLOW_NO_VULKAN");
  if (allow && std::string(allow) == "1") {
    WARN("no Vulkan device, GPU test skipped (AIW_ALLOW_NO_VULKAN=1): " << error);
    return nullptr;
  }
  FAIL("no Vulkan device for the [gpu] tests: "
       << error
       << "\nInstall lavapipe: apt-get install mesa-vulkan-drivers "
          "libvulkan1 vulkan-validationlayers, or set AIW_ALLOW_NO_VULKAN=1 to skip these tests");
  return nullptr;
}

// Fails the current test if the validation layer reported a warning or an error since the context was
// handed out by gpu_test_context() (or since the last call), and clears the messages.
inline void check_validation_clean(VulkanContext& ctx) {
  std::string all;
  for (const auto& m : ctx.validation_messages()) all += m + "\n";
  INFO("validation messages:\n" << all);
  CHECK(ctx.validation_errors() == 0);
  CHECK(ctx.validation_warnings() == 0);
  ctx.clear_validation_messages();
}

}  // namespace aiw::test
