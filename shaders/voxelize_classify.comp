// The last step of voxelize_skin / voxelize_occupancy on the GPU: one invocation per 32 voxels (one
// word of boundary bits, two of votes, eight of bytes) packs their bytes. mode 0: VoxelClass (Boundary 2, else Interior 1
// where at least 2 axes vote, else Exterior 0); mode 1: occupancy (1 where Boundary or Interior).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "dispatch.glsl"

#define LOCAL_SIZE 64
layout(local_size_x = LOCAL_SIZE) in;

layout(std430, binding = 0) readonly buffer Bits { uint bits[]; };
layout(std430, binding = 1) readonly buffer Votes { uint votes[]; };
layout(std430, binding = 2) writeonly buffer Out { uint out_words[]; };  // this chunk's words

layout(push_constant) uniform Push {
  uint first_word, words, voxels, mode;  // words: this chunk's output words (a multiple of 8 but the last)
} pc;

void main() {
  const uint id = linear_invocation_id(LOCAL_SIZE);
  const uint first = 8 * id;  // this invocation's first output word in the chunk
  if (first >= pc.words) return;
  const uint v0 = 4 * (pc.first_word + first);  // its first voxel, a multiple of 32
  const uint b = bits[v0 >> 5];
  const uint vote_words[2] = uint[2](votes[v0 >> 4], votes[(v0 >> 4) + 1 < (pc.voxels + 15) / 16 ? (v0 >> 4) + 1 : (v0 >> 4)]);
  for (uint q = 0; q < 8 && first + q < pc.words; ++q) {
    uint packed = 0;
    for (uint j = 0; j < 4; ++j) {
      const uint k = 4 * q + j;  // voxel v0 + k
      if (v0 + k >= pc.voxels) break;
      const bool boundary = ((b >> k) & 1u) != 0;
      const bool interior = ((vote_words[k >> 4] >> (2u * (k & 15u))) & 3u) >= 2;
      const uint cls = pc.mode == 0 ? (boundary ? 2u : (interior ? 1u : 0u)) : ((boundary || interior) ? 1u : 0u);
      packed |= cls << (8 * j);
    }
    out_words[first + q] = packed;
  }
}
