#include "anatomy/girth.hpp"

#include <algorithm>
#include <cmath>

#include "cpu/voxelize.hpp"

namespace aiw {

double ray_radius(const GridSpec& grid, const SolidFn& solid, const glm::dvec3& centre, const glm::dvec3& dir,
                  double max_radius, RayRule rule) {
  const double step = grid.width / 4;
  double last_solid = 0, exit = 0;
  bool was_inside = false;
  for (double r = 0; r <= max_radius; r += step) {
    const glm::ivec3 c = grid.voxel_of(centre + dir * r);
    const bool in = grid.contains(c) && solid(c);
    if (in) {
      last_solid = r;
      was_inside = true;
    } else if (rule == RayRule::FirstExit && was_inside) {
      exit = r;
      break;
    }
    if (!grid.contains(c) && r > 0) break;
  }
  if (rule == RayRule::FirstExit) return was_inside ? (exit > 0 ? exit : last_solid + step) : 0.0;
  return last_solid;
}

std::array<double, kHalfAxes> station_radii(const GridSpec& grid, const SolidFn& solid, const SegmentFrame& f, double t,
                                            double max_radius, RayRule rule) {
  const glm::dvec3 centre = f.origin + f.axis * (t * f.length);
  const glm::dvec3 dirs[kHalfAxes] = {f.u, -f.u, f.v, -f.v};
  const glm::dvec3 sides[kHalfAxes] = {f.v, f.v, f.u, f.u};
  const double c = std::cos(12.0 * 3.14159265358979 / 180), s = std::sin(12.0 * 3.14159265358979 / 180);
  std::array<double, kHalfAxes> out{};
  for (int h = 0; h < kHalfAxes; ++h) {
    double r[3];
    for (int k = -1; k <= 1; ++k) {
      const glm::dvec3 d = k == 0 ? dirs[h] : dirs[h] * c + sides[h] * (k * s);
      r[k + 1] = ray_radius(grid, solid, centre, d, max_radius, rule);
    }
    std::sort(r, r + 3);
    out[size_t(h)] = r[1];
  }
  return out;
}

std::vector<double> girth_stations(const std::string& segment) {
  const int n = segment.rfind("torso", 0) == 0 ? 9 : 5;
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back((i + 0.5) / n);
  return t;
}

void measure_template_girth(TemplateSkeleton& t, double voxel_mm) {
  for (TemplateSegment& seg : t.segments) {
    TriMesh family;
    for (const TemplatePart& p : t.parts)
      if (p.segment == (seg.family.empty() ? seg.name : seg.family)) family.append(p.mesh);
    const SegmentFrame f = template_segment_frame(t, seg);
    seg.stations = girth_stations(seg.name);
    seg.radii.clear();
    if (family.triangles.empty()) {
      seg.radii.assign(seg.stations.size(), {kSoftTissueMm, kSoftTissueMm, kSoftTissueMm, kSoftTissueMm});
      continue;
    }
    const glm::dvec3 lo = family.bbox_min(), hi = family.bbox_max();
    const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    const GridSpec grid = make_grid(lo, hi, std::clamp(int(std::ceil(extent / voxel_mm)), 8, 1024));
    const std::vector<uint8_t> occ = voxelize_occupancy(grid, family);
    const SolidFn solid = [&](const glm::ivec3& c) { return occ[size_t(grid.index(c.x, c.y, c.z))] != 0; };
    for (double st : seg.stations) {
      std::array<double, kHalfAxes> r = station_radii(grid, solid, f, st, 400.0, RayRule::Farthest);
      for (double& x : r) x += kSoftTissueMm;
      seg.radii.push_back(r);
    }
  }
}

}  // namespace aiw
