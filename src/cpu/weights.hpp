// Skinning weights from anatomic distances: the seed's Eq. 2 (after Dionne & de Lasa 2013),
//
//   w_ij = ( 1 / ((1 - alpha) d_ij + alpha d_ij^2) )^2,   alpha in [0, 1]              (Eq. 2)
//
// with d_ij in voxel widths (docs/method.md, "Stage 3: weights (Eq. 2)"), clamped below to kMinWeightDistance. Per
// vertex the weights are normalised, weights under `prune` (relative, after normalising) are dropped, the
// `max_influences` largest are kept (ties: lower bone index first) and renormalised to sum 1.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/shared_constants.h"

namespace aiw {

constexpr double kMinWeightDistance = 0.05;  // voxel widths: d below this counts as this

// Eq. 2 for one distance (voxel widths). Returns 0 for an infinite distance.
double eq2_weight(double d, double alpha);

// How distances become weights (`aiw bind --weights`): Eq. 2 per vertex (this file), or the heat diffusion over
// the skin of cpu/heat_weights.hpp, which reads only each vertex's nearest bones and their distance.
// Auto: heat without anatomy (GVB), Eq. 2 with it (AIW), as measured on the dev set (README, "Weights").
enum class WeightMethod { Auto, Heat, Eq2 };
const char* weight_method_name(WeightMethod method);  // "auto", "heat", "eq2"
WeightMethod resolve_weight_method(WeightMethod method, bool anatomy);
// The method named "auto", "heat" or "eq2" into `method`; false for any other name.
bool parse_weight_method(const std::string& name, WeightMethod& method);

struct WeightOptions {
  WeightMethod method = WeightMethod::Auto;
  double alpha = 0.7;      // Eq. 2 only, as prune
  double facing = 1.0;     // heat only: how much a vertex prefers the bone it faces away from (cpu/facing.hpp); 0 off
  bool visibility = true;  // heat only: a nearest bone behind the skin gives no heat (pipeline/bone_visibility.hpp)
  double chain_handover = 0.75;  // heat only: straight-line share between chains (pipeline/chain_handover.hpp); 0 off
  int max_influences = 4;        // 1..8
  double prune = 0.1;            // relative threshold, 0 keeps everything (default chosen by measuring, README)
};

struct VertexWeights {
  int count = 0;                                // influences used, 1..max_influences
  std::array<uint16_t, kMaxInfluences> bone{};  // bone indices, largest weight first
  std::array<float, kMaxInfluences> weight{};   // sum exactly 1 in float arithmetic up to 1e-7
};

// The prune: of `ranked` influences in decreasing weight order (`weight_at_rank(r)`, r = 0 the largest), how
// many are kept: at most max_influences, dropping from the end those whose share of `sum` is under the prune.
// The one rule both the weights and the --candidates tail (pipeline/candidate_tail.hpp) apply.
template <class WeightAtRank>
int pruned_count(int ranked, double sum, const WeightOptions& o, WeightAtRank weight_at_rank) {
  int keep = ranked < o.max_influences ? ranked : o.max_influences;
  while (keep > 1 && weight_at_rank(keep - 1) / sum < o.prune) --keep;
  return keep;
}

// The first `keep` (>= 1) of influences ranked largest first, `at(k)` = (bone, weight) of rank k, normalised over
// themselves: the ranks after the first get weight / sum, the first what they leave of 1, so the float sum is 1
// up to one rounding. The one normalisation of Eq. 2's weights (and its GPU twin's order) and the heat weights.
template <class At>
VertexWeights normalised_top(int keep, At at) {
  VertexWeights out;
  out.count = keep;
  double kept = 0;
  for (int k = 0; k < keep; ++k) kept += at(k).second;
  float others = 0;
  for (int k = keep - 1; k >= 1; --k) {
    out.bone[size_t(k)] = at(k).first;
    out.weight[size_t(k)] = float(at(k).second / kept);
    others += out.weight[size_t(k)];
  }
  out.bone[0] = at(0).first;
  out.weight[0] = 1.0f - others;
  return out;
}

// Throws aiw::Error(Usage) for options out of range and Error(Bind) for bones <= 0.
void check_weight_options(const WeightOptions& options, int bones);
// Throws aiw::Error(Bind) listing the first of the vertices that no bone reaches.
[[noreturn]] void fail_unreached_vertices(const std::vector<size_t>& vertices);

// distances: row-major vertices x bones, in voxel widths, +inf where a bone does not reach the vertex.
// `tail` (empty, or one per vertex): Eq. 2 weight of bones the rows leave out (the --candidates solve keeps
// only the K nearest: pipeline/candidate_tail.hpp), added to the total the prune shares are taken of; the
// kept weights are still normalised over the kept bones. Throws aiw::Error(Bind) listing the first vertices
// that no bone reaches.
std::vector<VertexWeights> weights_from_distances(const std::vector<double>& distances, int bones,
                                                  const WeightOptions& options, const std::vector<double>& tail = {});

// The distance stage's fixed-point rows (kUnreached where unreached) in voxel widths: d / kDistanceUnits +
// offsets[vertex] (the vertex's distance from its sample voxel's centre), +inf where unreached.
std::vector<double> distances_from_fixed_point(const std::vector<uint32_t>& distances,
                                               const std::vector<double>& offsets, int bones);

// weights_from_distances of the distance stage's output (distances_from_fixed_point). The CPU reference of
// weights_from_distances_gpu.
std::vector<VertexWeights> weights_from_fixed_point(const std::vector<uint32_t>& distances,
                                                    const std::vector<double>& offsets, int bones,
                                                    const WeightOptions& options, const std::vector<double>& tail = {});

}  // namespace aiw
