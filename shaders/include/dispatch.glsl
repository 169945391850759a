// Linear ids for dispatches that CommandRecorder::dispatch may lay out in 2D (when the group count
// exceeds maxComputeWorkGroupCount[0]): group = x + num_x * y.
//
// The workgroup size is passed in rather than read from gl_WorkGroupSize: glslang 12 folds
// gl_WorkGroupSize to (1,1,1) inside a function defined before the shader's
// `layout(local_size_x = N) in;`, and this file is included first. Reading it here made every
// group write group 0's elements shifted by one (caught by tests/test_gpu_layer.cpp).
#ifndef AIW_DISPATCH_GLSL
#define AIW_DISPATCH_GLSL

uint linear_group_id() { return gl_WorkGroupID.x + gl_NumWorkGroups.x * gl_WorkGroupID.y; }

// For 1D workgroups of `local_size` invocations (the shader's local_size_x).
uint linear_invocation_id(uint local_size) { return linear_group_id() * local_size + gl_LocalInvocationIndex; }

#endif
