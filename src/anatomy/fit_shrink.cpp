#include "anatomy/fit_shrink.hpp"

#include <algorithm>
#include <cmath>

#include "anatomy/mesh_edit.hpp"
#include "cpu/voxelize.hpp"

namespace aiw {
namespace {

// 1 where no Exterior voxel lies within Chebyshev distance `radius` (a (2 radius + 1)^3 block): three
// separable passes of a running maximum of the exterior mask along each axis.
std::vector<uint8_t> allowed_mask(const GridSpec& g, const std::vector<VoxelClass>& cls, int radius) {
  std::vector<uint8_t> ext(cls.size());
  for (size_t i = 0; i < cls.size(); ++i) ext[i] = cls[i] == VoxelClass::Exterior;
  const glm::ivec3 d = g.dims;
  const int64_t stride[3] = {1, d.x, int64_t(d.x) * d.y};
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<uint8_t> out(ext.size(), 0);
    const int n = d[axis];
    for (int64_t i = 0; i < int64_t(ext.size()); ++i) {
      const int c = g.coord(i)[axis];
      uint8_t m = 0;
      for (int k = std::max(0, c - radius); k <= std::min(n - 1, c + radius) && !m; ++k)
        m = ext[size_t(i + (k - c) * stride[axis])];
      out[size_t(i)] = m;
    }
    ext.swap(out);
  }
  for (auto& v : ext) v = !v;
  return ext;
}

// Moves vertices with phi < margin up the gradient until they reach it (at most 24 steps each).
void press(const FitField& f, TriMesh& m, double margin) {
  const glm::dvec3 lo = f.grid.origin + 0.5 * f.grid.width,
                   hi = f.grid.origin + (glm::dvec3(f.grid.dims) - 0.5) * f.grid.width;
  for (auto& v : m.positions) {
    glm::dvec3 p = glm::clamp(glm::dvec3(v), lo, hi);
    for (int step = 0; step < 24; ++step) {
      const double phi = f.sample(p);
      if (phi >= margin) break;
      const glm::dvec3 g = f.gradient(p);
      if (glm::length(g) < 1e-9) break;
      p = glm::clamp(p + glm::normalize(g) * ((margin - phi) * 0.7 + 0.05) * f.grid.width, lo, hi);
    }
    v = glm::vec3(p);
  }
}

// Drops the triangles of which a point (corners, edge midpoints, centroid) lies less than `depth` voxels
// inside the allowed region: what is left of a part that pressing could not fold in (triangles that
// span from one limb to another across the air).
TriMesh trim(const FitField& f, const TriMesh& m, double depth) {
  TriMesh out;
  out.positions = m.positions;
  for (const auto& t : m.triangles) {
    const glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
    const glm::dvec3 samples[7] = {a, b, c, 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a), (a + b + c) / 3.0};
    bool keep = true;
    for (const auto& q : samples) keep = keep && f.sample(q) >= depth;
    if (keep) out.triangles.push_back(t);
  }
  return compact_vertices(out);
}

double share_inside_skin(const FitField& f, const TriMesh& m) {
  size_t in = 0;
  for (const auto& v : m.positions) {
    const glm::ivec3 c = f.grid.voxel_of(glm::dvec3(v));
    in += f.grid.contains(c) && f.cls[size_t(f.grid.index(c.x, c.y, c.z))] != VoxelClass::Exterior;
  }
  return m.positions.empty() ? 0.0 : double(in) / double(m.positions.size());
}

bool fits(const FittedPart& p, const InsideCount& c) {
  if (c.voxels == 0) return false;
  if (p.part->kind == PartKind::Bone) return c.allowed == c.voxels;
  return double(c.allowed) >= 0.995 * double(c.voxels);
}

}  // namespace

double FitField::sample(const glm::dvec3& p) const {
  return sample_trilinear(block, phi, (p - grid.origin) / grid.width - 0.5);
}

glm::dvec3 FitField::gradient(const glm::dvec3& p) const {
  const double h = 0.5 * grid.width;
  return {sample(p + glm::dvec3(h, 0, 0)) - sample(p - glm::dvec3(h, 0, 0)),
          sample(p + glm::dvec3(0, h, 0)) - sample(p - glm::dvec3(0, h, 0)),
          sample(p + glm::dvec3(0, 0, h)) - sample(p - glm::dvec3(0, 0, h))};
}

FitField make_fit_field(const GridSpec& grid, std::vector<VoxelClass> cls, int gap, int threads) {
  FitField f;
  f.grid = grid;
  f.block.dims = grid.dims;
  f.cls = std::move(cls);
  f.allowed = allowed_mask(grid, f.cls, 1 + gap);
  std::vector<uint8_t> outside(f.allowed.size());
  for (size_t i = 0; i < outside.size(); ++i) outside[i] = !f.allowed[i];
  const std::vector<float> to_outside = squared_distance_transform(f.block, outside, threads);
  const std::vector<float> to_allowed = squared_distance_transform(f.block, f.allowed, threads);
  f.phi.resize(f.allowed.size());
  for (size_t i = 0; i < f.phi.size(); ++i)
    f.phi[i] = f.allowed[i] ? std::sqrt(to_outside[i]) - 0.5f : -(std::sqrt(std::min(to_allowed[i], 1e12f)) - 0.5f);
  return f;
}

InsideCount inside_count(const FitField& f, const TriMesh& mesh) {
  InsideCount c;
  const WindowOccupancy occ = voxelize_occupancy_window(f.grid, mesh);
  occ.for_each_occupied(f.grid, [&](int64_t i) {
    ++c.voxels;
    c.inside += f.cls[size_t(i)] != VoxelClass::Exterior;
    c.allowed += f.allowed[size_t(i)] != 0;
  });
  return c;
}

nlohmann::json shrink_to_fit(const FitField& f, std::vector<FittedPart>& parts) {
  nlohmann::json rep = nlohmann::json::array();
  for (FittedPart& p : parts) {
    if (!p.dropped.empty()) continue;
    const double share = share_inside_skin(f, p.mesh);
    if (share < 0.5) {
      p.dropped = "outside the skin (" + std::to_string(int(std::lround(100 * share))) + "% of its vertices inside)";
      p.mesh = {};
      continue;
    }
    const InsideCount before = inside_count(f, p.mesh);
    InsideCount after = before;
    int rounds = 0;
    for (double margin = 1.0; margin <= 3.0 && !fits(p, after); margin += 0.5, ++rounds) {
      press(f, p.mesh, margin);
      after = inside_count(f, p.mesh);
    }
    for (double depth = 0.6; depth <= 1.81 && !fits(p, after); depth += 0.6, ++rounds) {
      p.mesh = trim(f, p.mesh, depth);
      after = inside_count(f, p.mesh);
    }
    if (!fits(p, after)) {
      p.dropped = "does not fit inside the skin at this resolution (" + std::to_string(after.allowed) + " of its " +
                  std::to_string(after.voxels) + " voxels are at least one voxel inside)";
      p.mesh = {};
    }
    rep.push_back({{"part", p.part->name},
                   {"voxels_before", before.voxels},
                   {"with_gap_before", before.allowed},
                   {"voxels", after.voxels},
                   {"inside_skin", after.inside},
                   {"with_gap", after.allowed},
                   {"press_rounds", rounds},
                   {"kept", p.dropped.empty()}});
  }
  return rep;
}

}  // namespace aiw
