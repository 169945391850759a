// Embeds the SPIR-V headers of shaders/lbs.comp and shaders/render_*.vert/.frag (see CMakeLists.txt).
#include "gpu/shaders_render.hpp"

#include <cstdint>  // the generated headers use uint32_t without including it

#include "shaders/lbs.h"
#include "shaders/render_lit.h"
#include "shaders/render_mesh.h"

namespace aiw::shaders {

#define AIW_SHADER(name) \
  ShaderCode name() { return {#name, name##_spv, sizeof(name##_spv)}; }
AIW_SHADER(lbs)
AIW_SHADER(render_mesh)
AIW_SHADER(render_lit)
#undef AIW_SHADER

}  // namespace aiw::shaders
