// The heat weights' rows completed beyond the K nearest bones (heat_candidates.hpp).
#include "pipeline/heat_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "cpu/reverse_search.hpp"
#include "cpu/weights.hpp"

namespace aiw {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMargin = 1e-9;  // relative: the rounding of the selection's arithmetic

double row_min(const std::vector<double>& rows, size_t v, size_t nb) {
  return *std::min_element(rows.begin() + long(v * nb), rows.begin() + long((v + 1) * nb));
}

// The selection rows of the K nearest, as the heat weights compute them (pipeline/chain_handover.cpp).
struct RowChoice {
  std::vector<double> d, facing, blend;  // blend: empty without the hand-over
};

RowChoice row_choice(const HeatRowsInput& in, const std::vector<uint32_t>& sampled, NearestSources& sources) {
  RowChoice out;
  out.d = distances_from_fixed_point(sampled, *in.offsets, int(in.problem->bones()));
  out.facing = facing_or_plain(*in.mesh, out.d, sources, in.facing);
  if (in.handover > 0)
    out.blend = facing_or_plain(*in.mesh, blend_distances(*in.mesh, out.d, *in.bones, in.width, in.handover), sources,
                                in.facing);
  return out;
}

// A left-out bone that could be chosen at a vertex: it must be found, or shown to lie beyond `limit` (fixed-point
// units from the sample voxel).
struct Open {
  uint32_t bone;
  double limit;
};

// Per vertex: its left-out bones that could be chosen, with the distance up to which each must be known
// (heat_candidates.hpp); empty where none can.
std::vector<std::vector<Open>> open_bones(const HeatRowsInput& in, const std::vector<uint32_t>& sampled,
                                          NearestSources& sources) {
  const DistanceProblem& p = *in.problem;
  const size_t nv = in.mesh->positions.size(), nb = p.bones();
  const RowChoice rc = row_choice(in, sampled, sources);
  const double reach = in.facing > 0 ? (2.0 + in.facing) / in.facing : kInf;
  const std::vector<glm::dvec3> normal = in.facing > 0 ? outward_vertex_normals(*in.mesh) : std::vector<glm::dvec3>{};
  std::vector<SourceChunks> chunks;
  for (const auto& s : p.sources) chunks.push_back(source_chunks(*p.graph, s));
  std::vector<std::vector<Open>> out(nv);
  for (size_t v = 0; v < nv; ++v) {
    if ((*in.kth)[v] == kUnreached || (*in.sample)[v] < 0) continue;
    const double nearest = row_min(rc.d, v, nb), off = (*in.offsets)[v];
    const double chosen_f = row_min(rc.facing, v, nb) * (1 + in.tie) * (1 + kMargin);
    const double chosen_h = rc.blend.empty() ? 0 : row_min(rc.blend, v, nb) * (1 + in.tie) * (1 + kMargin);
    const glm::ivec3 c = p.graph->coord_of(uint32_t((*in.sample)[v]));
    const glm::dvec3 pos(in.mesh->positions[v]);
    for (size_t b = 0; b < nb; ++b) {
      if (sampled[v * nb + b] != kUnreached) continue;
      const double line = std::sqrt(nearest_source_sq(chunks[b], c));
      if (!std::isfinite(line)) continue;  // a bone without sources reaches nothing
      const double lower =
          std::max(double((*in.kth)[v]), std::floor(line * kUnitsPerWidthAtLeast)) / kDistanceUnits + off;
      const double straight = rc.blend.empty() ? 0 : straight_distance(*in.bones, b, pos) / in.width;
      // the largest distance at which b could be chosen, given its selection distance per unit distance: 2 / (cos
      // + 1 + facing), or 1 without facing; it falls as `per` grows
      auto limit_at = [&](double per) {
        const double limit = std::min(chosen_f / per, nearest * reach * (1 + kMargin));
        if (rc.blend.empty()) return limit;
        if (in.handover >= 1) return straight * per <= chosen_h ? kInf : limit;
        return std::max(limit, (chosen_h / per - in.handover * straight) / (1 - in.handover));
      };
      if (in.facing > 0 && lower > limit_at(2.0 / (2.0 + in.facing))) continue;  // not even at the best cosine
      const double per =
          in.facing > 0 ? 2.0 / (facing_cosine(normal[v], pos, sources.find(v, uint32_t(b))) + 1.0 + in.facing) : 1.0;
      if (const double limit = limit_at(per); lower <= limit)
        out[v].push_back({uint32_t(b), (limit - off) * kDistanceUnits});
    }
  }
  return out;
}

}  // namespace

HeatRows complete_heat_rows(const HeatRowsInput& in, NearestSources& sources, std::vector<uint32_t>& sampled) {
  HeatRows out;
  const size_t nv = in.mesh->positions.size(), nb = in.problem->bones();
  if (in.kth->empty()) return out;
  if (sampled.size() != nv * nb || in.kth->size() != nv || in.sample->size() != nv || in.offsets->size() != nv)
    fail(ErrorKind::Internal, "heat rows: inputs of different sizes");
  const std::vector<std::vector<Open>> open = open_bones(in, sampled, sources);
  std::vector<double> within(nb, -1);  // per bone: the farthest it must be known at, fixed point
  for (size_t v = 0; v < nv; ++v) {
    out.searched += !open[v].empty();
    for (const Open& o : open[v]) within[o.bone] = std::max(within[o.bone], o.limit);
  }
  std::vector<uint32_t> solve;  // the bones open at some vertex
  for (size_t b = 0; b < nb; ++b)
    if (within[b] >= 0) solve.push_back(uint32_t(b));
  std::vector<uint64_t> settled(solve.size(), 0);
  parallel_for(solve.size(), in.threads, [&](size_t i) {  // each bone writes its own column of the rows
    const uint32_t b = solve[i];
    const uint64_t until = within[b] < double(kUnreached) ? uint64_t(std::ceil(within[b])) : kEveryVoxel;
    const std::vector<uint32_t> field = anatomic_distance_dijkstra(*in.problem, b, until);
    for (size_t v = 0; v < nv; ++v)
      if (sampled[v * nb + b] == kUnreached && (*in.sample)[v] >= 0)
        sampled[v * nb + b] = field[size_t((*in.sample)[v])];
    for (uint32_t d : field) settled[i] += d != kUnreached;
  });
  for (uint64_t n : settled) out.settled += n;
  return out;
}

std::vector<double> heat_distances(const HeatRowsInput& in, const std::vector<uint32_t>& sampled) {
  const DistanceProblem& p = *in.problem;
  const size_t nb = p.bones(), nv = in.offsets->size();
  std::vector<double> d = distances_from_fixed_point(sampled, *in.offsets, int(nb));
  if (in.kth->empty()) return d;
  const std::vector<uint32_t>& part = *in.component;
  const uint32_t parts = part.empty() ? 0 : *std::max_element(part.begin(), part.end()) + 1;
  std::vector<std::vector<char>> reaches(nb, std::vector<char>(parts, 0));  // [bone][part]
  for (size_t b = 0; b < nb; ++b)
    for (uint32_t s : p.sources[b]) reaches[b][part[s]] = 1;
  for (size_t v = 0; v < nv; ++v) {
    if ((*in.kth)[v] == kUnreached || (*in.sample)[v] < 0) continue;  // no bone beyond the row reaches it
    const uint32_t at = part[size_t((*in.sample)[v])];
    for (size_t b = 0; b < nb; ++b)
      if (sampled[v * nb + b] == kUnreached && reaches[b][at]) d[v * nb + b] = kBeyondRows;
  }
  return d;
}

}  // namespace aiw
