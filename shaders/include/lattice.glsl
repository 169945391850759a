// Exact 64-bit signed integers for the voxelizer's lattice arithmetic (src/cpu/voxelize.hpp), emulated
// with pairs of 32-bit words, so the kernels need no shaderInt64 (no Int64 capability in the SPIR-V)
// and run on every Vulkan 1.2 device. An i64 is a uvec2 (x = low word, y = high word) in two's complement, the
// memory layout of a host int64_t, so int64 values uploaded by the host are read as uvec2 directly.
// Sums and products wrap modulo 2^64 like the host's; the voxelizer's bounds (voxelize.hpp) keep
// every value it computes inside int64, so they are exact. Only the operations the voxelizer needs.
#ifndef AIW_LATTICE_GLSL
#define AIW_LATTICE_GLSL

#define i64 uvec2

i64 i64_from(int v) { return uvec2(uint(v), v < 0 ? 0xFFFFFFFFu : 0u); }

i64 add64(i64 a, i64 b) {
  uint carry;
  const uint lo = uaddCarry(a.x, b.x, carry);
  return uvec2(lo, a.y + b.y + carry);
}

i64 sub64(i64 a, i64 b) {
  uint borrow;
  const uint lo = usubBorrow(a.x, b.x, borrow);
  return uvec2(lo, a.y - b.y - borrow);
}

// The full product of two int32 values.
i64 mul32x32(int a, int b) {
  int hi, lo;
  imulExtended(a, b, hi, lo);
  return uvec2(uint(lo), uint(hi));
}

// a * b modulo 2^64 (b sign-extended to 64 bits).
i64 mul64x32(i64 a, int b) {
  uint hi, lo;
  umulExtended(a.x, uint(b), hi, lo);
  const uint b_hi = b < 0 ? 0xFFFFFFFFu : 0u;
  return uvec2(lo, hi + a.y * uint(b) + a.x * b_hi);
}

bool lt64(i64 a, i64 b) { return int(a.y) < int(b.y) || (a.y == b.y && a.x < b.x); }
bool le64(i64 a, i64 b) { return !lt64(b, a); }
bool is_zero64(i64 a) { return a.x == 0u && a.y == 0u; }
bool is_negative64(i64 a) { return int(a.y) < 0; }
bool is_positive64(i64 a) { return !is_negative64(a) && !is_zero64(a); }

#endif
