// Embeds the SPIR-V of the voxelizer's kernels (shaders/voxelize_*.comp, compiled at build time into
// <build>/shaders/<name>.h; see CMakeLists.txt).
#include <cstdint>  // the generated headers use uint32_t without including it

#include "gpu/gpu_voxelize.hpp"
#include "shaders/voxelize_boundary.h"
#include "shaders/voxelize_classify.h"
#include "shaders/voxelize_crossings.h"
#include "shaders/voxelize_sweep.h"

namespace aiw::shaders {

#define AIW_SHADER(name) \
  ShaderCode name() { return {#name, name##_spv, sizeof(name##_spv)}; }
AIW_SHADER(voxelize_boundary)
AIW_SHADER(voxelize_crossings)
AIW_SHADER(voxelize_sweep)
AIW_SHADER(voxelize_classify)
#undef AIW_SHADER

}  // namespace aiw::shaders
