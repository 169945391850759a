// The SPIR-V of the skinning kernel and the offscreen renderer's shaders, compiled at build time
// (shaders/lbs.comp, shaders/render_*.vert/.frag -> <build>/shaders/<name>.h) and embedded here. Kept
// apart from gpu/shaders.hpp so the preview code owns its own registry.
#pragma once
#include "gpu/vk_context.hpp"

namespace aiw::shaders {

ShaderCode lbs();          // shaders/lbs.comp: linear blend skinning of positions and normals
ShaderCode render_mesh();  // shaders/render_mesh.vert: vertex pulling from storage buffers
ShaderCode render_lit();   // shaders/render_lit.frag: Lambert + ambient, two-sided

}  // namespace aiw::shaders
