// The SPIR-V of shaders/*.comp, compiled at build time into <build>/shaders/<name>.h and embedded here.
#pragma once
#include "gpu/vk_context.hpp"

namespace aiw::shaders {

ShaderCode distance_relax();     // shaders/distance_relax.comp: a pass of the brick relaxation of Eq. 1
ShaderCode distance_mark();      // shaders/distance_mark.comp: the bricks the next pass visits
ShaderCode distance_finalize();  // shaders/distance_finalize.comp: next pass's indirect arguments
ShaderCode distance_init();      // shaders/distance_init.comp: fields to FAR / NOWHERE
ShaderCode distance_seed();      // shaders/distance_seed.comp: sources to 0
ShaderCode distance_sample();    // shaders/distance_sample.comp: distances at one voxel per vertex
ShaderCode test_iota();          // shaders/test_iota.comp: a test kernel of the Vulkan layer

}  // namespace aiw::shaders
