// Linear ids for dispatches that CommandRecorder::dispatch may lay out in 2D (when the group count
// exceeds maxComputeWorkGroupCount[0]): group = x + num_x * y.
#ifndef AIW_DISPATCH_GLSL
#define AIW_DISPATCH_GLSL

uint linear_group_id() { return gl_WorkGroupID.x + gl_NumWorkGroups.x * gl_WorkGroupID.y; }

// For 1D workgroups (local_size_y = local_size_z = 1).
uint linear_invocation_id() { return linear_group_id() * gl_WorkGroupSize.x + gl_LocalInvocationIndex; }

#endif
