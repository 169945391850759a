// VulkanError and AIW_VK_CHECK: the one way a failed Vulkan call leaves the GPU layer.
//
// AIW_VK_CHECK(expr) evaluates a VkResult expression and, unless it is VK_SUCCESS (or another
// non-error code such as VK_INCOMPLETE), throws aiw::VulkanError carrying the result, the
// expression text, the file and the line. VulkanError is an aiw::Error of kind Device, so the
// command line maps it to exit code 6 like every other device problem.
#pragma once
#include "vk/vk_api.hpp"

#include <string>

#include "core/error.hpp"

namespace aiw {

// The enum name of a VkResult ("VK_ERROR_OUT_OF_DEVICE_MEMORY"), or its number when unknown.
std::string vk_result_name(VkResult result);

class VulkanError : public Error {
 public:
  VulkanError(VkResult result, const std::string& expression, const char* file, int line)
      : Error(ErrorKind::Device, "Vulkan call failed with " + vk_result_name(result) + ": " + expression + " (" + file +
                                     ":" + std::to_string(line) + ")"),
        result_(result), expression_(expression), file_(file), line_(line) {}
  VkResult result() const { return result_; }
  const std::string& expression() const { return expression_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  VkResult result_;
  std::string expression_;
  std::string file_;
  int line_;
};

}  // namespace aiw

#define AIW_VK_CHECK(expr)                                                                       \
  do {                                                                                           \
    const VkResult aiw_vk_result_ = (expr);                                                      \
    if (aiw_vk_result_ < 0) throw ::aiw::VulkanError(aiw_vk_result_, #expr, __FILE__, __LINE__); \
  } while (0)
