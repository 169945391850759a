// Embeds the SPIR-V headers that glslangValidator generated from shaders/*.comp (see CMakeLists.txt).
#include "gpu/shaders.hpp"

#include <cstdint>  // the generated headers use uint32_t without including it

#include "shaders/distance_finalize.h"
#include "shaders/distance_init.h"
#include "shaders/distance_mark.h"
#include "shaders/distance_relax.h"
#include "shaders/distance_sample.h"
#include "shaders/distance_seed.h"
#include "shaders/test_iota.h"

namespace aiw::shaders {

#define AIW_SHADER(name) \
  ShaderCode name() { return {#name, name##_spv, sizeof(name##_spv)}; }
AIW_SHADER(distance_relax)
AIW_SHADER(distance_finalize)
AIW_SHADER(distance_init)
AIW_SHADER(distance_mark)
AIW_SHADER(distance_seed)
AIW_SHADER(distance_sample)
AIW_SHADER(test_iota)
#undef AIW_SHADER

}  // namespace aiw::shaders
