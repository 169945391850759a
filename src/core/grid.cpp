#include "core/grid.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace aiw {

glm::i64vec3 GridSpec::snap(const glm::dvec3& p) const {
  const glm::dvec3 q = (p - origin) / width * double(kLatticeUnits);
  return {std::llround(q.x), std::llround(q.y), std::llround(q.z)};
}

GridSpec make_grid(const glm::dvec3& bmin, const glm::dvec3& bmax, int resolution) {
  if (resolution < 8 || resolution > kMaxResolution)
    fail(ErrorKind::Usage,
         "resolution " + std::to_string(resolution) + " is outside 8.." + std::to_string(kMaxResolution));
  const glm::dvec3 ext = bmax - bmin;
  if (!(std::isfinite(ext.x) && std::isfinite(ext.y) && std::isfinite(ext.z)) || ext.x < 0 || ext.y < 0 || ext.z < 0)
    fail(ErrorKind::Input, "the mesh has no finite bounding box (no vertices, or NaN positions)");
  const double longest = std::max(ext.x, std::max(ext.y, ext.z));
  if (!(longest > 0)) fail(ErrorKind::Input, "the mesh has zero extent: all vertices are at one point");
  GridSpec g;
  g.width = longest / resolution;
  for (int a = 0; a < 3; ++a) {
    const int inner = std::max(1, int(std::ceil(ext[a] / g.width - 1e-9)));
    g.dims[a] = inner + 2 * kGridMargin;
    // centre the box inside its voxels so both sides get the same slack
    const double slack = inner * g.width - ext[a];
    g.origin[a] = bmin[a] - kGridMargin * g.width - 0.5 * slack;
  }
  return g;
}

}  // namespace aiw
