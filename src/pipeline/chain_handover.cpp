#include "pipeline/chain_handover.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aiw {

namespace {

double segment_distance(const Segment& s, const glm::dvec3& p) {
  const glm::dvec3 d = s.b - s.a;
  const double l2 = glm::dot(d, d);
  const double t = l2 > 0 ? std::clamp(glm::dot(p - s.a, d) / l2, 0.0, 1.0) : 0.0;
  return glm::length(p - (s.a + t * d));
}

size_t nearest(const double* row, size_t nb) { return size_t(std::min_element(row, row + nb) - row); }

}  // namespace

double straight_distance(const HeatBones& bones, size_t b, const glm::dvec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : bones.segments[b]) best = std::min(best, segment_distance(s, p));
  if (bones.segments[b].empty())
    for (const glm::dvec3& q : bones.points[b]) best = std::min(best, glm::length(p - q));
  return best;
}

std::vector<double> facing_or_plain(const TriMesh& mesh, const std::vector<double>& distances, NearestSources& sources,
                                    double facing) {
  return facing > 0 ? facing_distances(mesh, distances, sources, facing) : distances;
}

std::vector<double> straight_distances(const TriMesh& mesh, const std::vector<double>& distances,
                                       const HeatBones& bones, double width) {
  const size_t nv = mesh.positions.size(), nb = bones.points.size();
  std::vector<double> out(distances.size(), std::numeric_limits<double>::infinity());
  for (size_t v = 0; v < nv; ++v)
    for (size_t b = 0; b < nb; ++b)
      if (std::isfinite(distances[v * nb + b]))
        out[v * nb + b] = straight_distance(bones, b, glm::dvec3(mesh.positions[v])) / width;
  return out;
}

std::vector<double> blend_distances(const TriMesh& mesh, const std::vector<double>& distances, const HeatBones& bones,
                                    double width, double handover) {
  std::vector<double> blend = straight_distances(mesh, distances, bones, width);
  for (size_t i = 0; i < blend.size(); ++i)
    if (std::isfinite(blend[i])) blend[i] = handover * blend[i] + (1.0 - handover) * distances[i];
  return blend;
}

std::vector<double> heat_selection(const TriMesh& mesh, const std::vector<double>& distances, const HeatBones& bones,
                                   NearestSources& sources, double width, double facing, double handover) {
  if (handover <= 0) return facing > 0 ? facing_distances(mesh, distances, sources, facing) : std::vector<double>{};
  const size_t nv = mesh.positions.size(), nb = bones.points.size();
  std::vector<double> rows = facing_or_plain(mesh, distances, sources, facing);
  const std::vector<double> straight_rows =
      facing_or_plain(mesh, blend_distances(mesh, distances, bones, width, handover), sources, facing);
  for (size_t v = 0; v < nv; ++v) {
    const int link = bones.links[nearest(&rows[v * nb], nb)][nearest(&straight_rows[v * nb], nb)];
    if (link < 0 || link > 1)
      std::copy(straight_rows.begin() + long(v * nb), straight_rows.begin() + long((v + 1) * nb),
                rows.begin() + long(v * nb));
  }
  return rows;
}

}  // namespace aiw
