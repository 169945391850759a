// Starts the distance fields of a group of bones: FAR (not reached yet) at every traversable slot,
// NOWHERE at the others (see distance_relax.comp): dist[b * stride + s] for s < stride.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "dispatch.glsl"
#include "distance_bricks.glsl"

#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;

layout(std430, binding = 0) writeonly buffer Dist { uint dist[]; };
layout(std430, binding = 1) readonly buffer SlotClass { uint slot_class[]; };

layout(push_constant) uniform Push {
  uint count;   // bones * stride
  uint stride;  // slots per bone
} pc;

void main() {
  const uint i = linear_invocation_id(LOCAL_SIZE);
  if (i < pc.count) dist[i] = slot_class[i % pc.stride] == NOT_TRAVERSABLE ? NOWHERE : FAR;
}
