// Restarts the bricks a bone's field was written in, for the next bone that takes its place in the group:
// FAR at every traversable slot, NOWHERE at the others (as anatomic_distance_init.comp does for a whole
// field). The K-nearest solve (src/gpu/nearest_bones_gpu.cpp) runs many small groups one after the other;
// each later bone reaches a small part of the body, so restarting only the bricks the previous occupant of
// its place wrote costs that part instead of the whole field. One invocation per voxel of the listed
// entries (bone of the group * nbricks + brick).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "dispatch.glsl"
#include "anatomic_distance_bricks.glsl"

#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;

layout(std430, binding = 0) writeonly buffer Dist { uint dist[]; };  // [bone][slot]
layout(std430, binding = 1) readonly buffer SlotClass { uint slot_class[]; };
layout(std430, binding = 2) readonly buffer Entries { uint entries[]; };  // bone * nbricks + brick

layout(push_constant) uniform Push {
  uint count;    // listed entries * BRICK_VOXELS
  uint nbricks;
  uint stride;   // slots per bone
} pc;

void main() {
  const uint i = linear_invocation_id(LOCAL_SIZE);
  if (i >= pc.count) return;
  const uint entry = entries[i / BRICK_VOXELS];
  const uint bone = entry / pc.nbricks;
  const uint slot = (entry - bone * pc.nbricks) * BRICK_VOXELS + i % BRICK_VOXELS;
  dist[bone * pc.stride + slot] = slot_class[slot] == NOT_TRAVERSABLE ? NOWHERE : FAR;
}
