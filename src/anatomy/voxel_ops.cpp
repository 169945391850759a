#include "anatomy/voxel_ops.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"

namespace aiw {
namespace {

constexpr float kFar = 1e20f;

// One line of the 1D squared distance transform: d[q] = min_p (q - p)^2 + f[p]. Scratch buffers v, z.
void edt_1d(const float* f, float* d, int n, std::vector<int>& v, std::vector<float>& z) {
  v.resize(size_t(n));
  z.resize(size_t(n) + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kFar) continue;
    if (k < 0) {
      k = 0, v[0] = q, z[0] = -INFINITY, z[1] = INFINITY;
      continue;
    }
    auto meet = [&](int p) {
      return ((f[q] + float(q) * float(q)) - (f[p] + float(p) * float(p))) / (2.0f * float(q - p));
    };
    float s = meet(v[size_t(k)]);
    while (s <= z[size_t(k)]) --k, s = meet(v[size_t(k)]);  // stops at k = 0: z[0] = -inf
    ++k;
    v[size_t(k)] = q, z[size_t(k)] = s, z[size_t(k) + 1] = INFINITY;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q] = kFar;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[size_t(j) + 1] < float(q)) ++j;
    const float dq = float(q - v[size_t(j)]);
    d[q] = dq * dq + f[v[size_t(j)]];
  }
}

// Runs edt_1d along `axis` on every line of the block, in place.
void edt_axis(const VoxelBlock& b, std::vector<float>& g, int axis, int threads) {
  const int n = b.dims[axis];
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const size_t lines = size_t(b.dims[a1]) * size_t(b.dims[a2]);
  const size_t stride = axis == 0 ? 1 : axis == 1 ? size_t(b.dims.x) : size_t(b.dims.x) * size_t(b.dims.y);
  parallel_for(
      lines, threads,
      [&](size_t line) {
        thread_local std::vector<float> in, out, z;
        thread_local std::vector<int> v;
        in.resize(size_t(n)), out.resize(size_t(n));
        glm::ivec3 c(0);
        c[a1] = int(line % size_t(b.dims[a1]));
        c[a2] = int(line / size_t(b.dims[a1]));
        const size_t base = b.index(c.x, c.y, c.z);
        for (int q = 0; q < n; ++q) in[size_t(q)] = g[base + size_t(q) * stride];
        edt_1d(in.data(), out.data(), n, v, z);
        for (int q = 0; q < n; ++q) g[base + size_t(q) * stride] = std::min(out[size_t(q)], kFar);
      },
      64);
}

}  // namespace

std::vector<float> squared_distance_transform(const VoxelBlock& block, const std::vector<uint8_t>& mask, int threads) {
  std::vector<float> g(block.count());
  for (size_t i = 0; i < g.size(); ++i) g[i] = mask[i] ? 0.0f : kFar;
  for (int axis = 0; axis < 3; ++axis) edt_axis(block, g, axis, threads);
  return g;
}

std::vector<uint8_t> dilate(const VoxelBlock& block, const std::vector<uint8_t>& mask, double radius, int threads) {
  const std::vector<float> d2 = squared_distance_transform(block, mask, threads);
  const float r2 = float(radius * radius);
  std::vector<uint8_t> out(mask.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = d2[i] <= r2 ? 1 : 0;
  return out;
}

std::vector<uint8_t> close_mask(const VoxelBlock& block, const std::vector<uint8_t>& mask, double radius, int threads) {
  if (radius <= 0) return mask;
  std::vector<uint8_t> grown = dilate(block, mask, radius, threads);
  for (auto& v : grown) v = !v;  // the outside of the dilation
  std::vector<uint8_t> out = dilate(block, grown, radius, threads);
  for (size_t i = 0; i < out.size(); ++i) out[i] = (!out[i] || mask[i]) ? 1 : 0;
  return out;
}

size_t fill_cavities(const VoxelBlock& b, std::vector<uint8_t>& mask) {
  std::vector<uint8_t> outside(mask.size(), 0);
  std::vector<size_t> stack;
  auto push = [&](int x, int y, int z) {
    const size_t i = b.index(x, y, z);
    if (!mask[i] && !outside[i]) outside[i] = 1, stack.push_back(i);
  };
  for (int z = 0; z < b.dims.z; ++z)
    for (int y = 0; y < b.dims.y; ++y)
      for (int x = 0; x < b.dims.x; ++x)
        if (x == 0 || y == 0 || z == 0 || x == b.dims.x - 1 || y == b.dims.y - 1 || z == b.dims.z - 1) push(x, y, z);
  const size_t sx = 1, sy = size_t(b.dims.x), sz = size_t(b.dims.x) * size_t(b.dims.y);
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    const int x = int(i % sy), y = int(i / sy % size_t(b.dims.y)), z = int(i / sz);
    (void)sx;
    if (x > 0) push(x - 1, y, z);
    if (x < b.dims.x - 1) push(x + 1, y, z);
    if (y > 0) push(x, y - 1, z);
    if (y < b.dims.y - 1) push(x, y + 1, z);
    if (z > 0) push(x, y, z - 1);
    if (z < b.dims.z - 1) push(x, y, z + 1);
  }
  size_t filled = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (!mask[i] && !outside[i]) mask[i] = 1, ++filled;
  return filled;
}

std::vector<float> signed_distance(const VoxelBlock& block, const std::vector<uint8_t>& solid, int threads) {
  std::vector<float> out = squared_distance_transform(block, solid, threads);
  std::vector<uint8_t> empty(solid.size());
  for (size_t i = 0; i < solid.size(); ++i) empty[i] = !solid[i];
  const std::vector<float> in = squared_distance_transform(block, empty, threads);
  for (size_t i = 0; i < out.size(); ++i) out[i] = solid[i] ? -(std::sqrt(in[i]) - 0.5f) : std::sqrt(out[i]) - 0.5f;
  return out;
}

void gaussian_blur(const VoxelBlock& b, std::vector<float>& field, double sigma, int threads) {
  if (sigma <= 0) return;
  const int radius = std::max(1, int(std::ceil(3 * sigma)));
  std::vector<float> kernel(size_t(2 * radius + 1));
  double sum = 0;
  for (int i = -radius; i <= radius; ++i)
    sum += kernel[size_t(i + radius)] = float(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (auto& k : kernel) k = float(k / sum);
  for (int axis = 0; axis < 3; ++axis) {
    const int n = b.dims[axis];
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const size_t lines = size_t(b.dims[a1]) * size_t(b.dims[a2]);
    const size_t stride = axis == 0 ? 1 : axis == 1 ? size_t(b.dims.x) : size_t(b.dims.x) * size_t(b.dims.y);
    parallel_for(
        lines, threads,
        [&](size_t line) {
          thread_local std::vector<float> in;
          in.resize(size_t(n));
          glm::ivec3 c(0);
          c[a1] = int(line % size_t(b.dims[a1]));
          c[a2] = int(line / size_t(b.dims[a1]));
          const size_t base = b.index(c.x, c.y, c.z);
          for (int q = 0; q < n; ++q) in[size_t(q)] = field[base + size_t(q) * stride];
          for (int q = 0; q < n; ++q) {
            float acc = 0;
            for (int k = -radius; k <= radius; ++k)
              acc += kernel[size_t(k + radius)] * in[size_t(std::clamp(q + k, 0, n - 1))];
            field[base + size_t(q) * stride] = acc;
          }
        },
        64);
  }
}

float sample_trilinear(const VoxelBlock& b, const std::vector<float>& f, const glm::dvec3& p) {
  const glm::dvec3 q = glm::clamp(p, glm::dvec3(0.0), glm::dvec3(b.dims - 1));
  const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(q)), glm::max(b.dims - 2, glm::ivec3(0)));
  const glm::ivec3 i1 = glm::min(i0 + 1, b.dims - 1);
  const glm::dvec3 t = q - glm::dvec3(i0);
  auto at = [&](int x, int y, int z) { return double(f[b.index(x, y, z)]); };
  const double c00 = at(i0.x, i0.y, i0.z) * (1 - t.x) + at(i1.x, i0.y, i0.z) * t.x;
  const double c10 = at(i0.x, i1.y, i0.z) * (1 - t.x) + at(i1.x, i1.y, i0.z) * t.x;
  const double c01 = at(i0.x, i0.y, i1.z) * (1 - t.x) + at(i1.x, i0.y, i1.z) * t.x;
  const double c11 = at(i0.x, i1.y, i1.z) * (1 - t.x) + at(i1.x, i1.y, i1.z) * t.x;
  const double c0 = c00 * (1 - t.y) + c10 * t.y, c1 = c01 * (1 - t.y) + c11 * t.y;
  return float(c0 * (1 - t.z) + c1 * t.z);
}

}  // namespace aiw
