// Eq. 2 and the top-K selection on the CPU.
#include "cpu/weights.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "cpu/anatomic_distance.hpp"

namespace aiw {

double eq2_weight(double d, double alpha) {
  if (!std::isfinite(d)) return 0.0;
  d = std::max(d, kMinWeightDistance);
  const double denom = (1.0 - alpha) * d + alpha * d * d;
  const double w = 1.0 / denom;
  return w * w;
}

// `tail`: Eq. 2 weight of the bones the row does not hold (pipeline/candidate_tail.hpp), added to the sum the
// prune compares shares against, after the row's own weights (adding 0 changes nothing).
static VertexWeights select_top(const double* row, int bones, const WeightOptions& o, double tail,
                                std::vector<int>& order, std::vector<double>& w) {
  w.assign(bones, 0.0);
  double sum = 0;
  for (int b = 0; b < bones; ++b) sum += (w[b] = eq2_weight(row[b], o.alpha));
  sum += tail;
  VertexWeights out;
  if (!(sum > 0)) return out;
  order.clear();
  for (int b = 0; b < bones; ++b)
    if (w[b] > 0) order.push_back(b);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return w[a] != w[b] ? w[a] > w[b] : a < b; });
  const int keep = pruned_count(int(order.size()), sum, o, [&](int r) { return w[order[size_t(r)]]; });
  return normalised_top(keep, [&](int k) { return std::pair<uint16_t, double>(uint16_t(order[k]), w[order[k]]); });
}

void check_weight_options(const WeightOptions& o, int bones) {
  if (o.max_influences < 1 || o.max_influences > kMaxInfluences)
    fail(ErrorKind::Usage, "max influences must be 1..8, not " + std::to_string(o.max_influences));
  if (!(o.alpha >= 0 && o.alpha <= 1)) fail(ErrorKind::Usage, "alpha must be in [0, 1]");
  if (!(o.prune >= 0 && o.prune < 1)) fail(ErrorKind::Usage, "prune must be in [0, 1)");
  if (!(o.facing >= 0 && o.facing <= 100)) fail(ErrorKind::Usage, "facing must be in [0, 100]");
  if (!(o.chain_handover >= 0 && o.chain_handover <= 1)) fail(ErrorKind::Usage, "chain-handover must be in [0, 1]");
  if (bones <= 0) fail(ErrorKind::Bind, "no bone can carry weight");
}

void fail_unreached_vertices(const std::vector<size_t>& unreached) {
  std::string list;
  for (size_t i = 0; i < unreached.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(unreached[i]);
  fail(ErrorKind::Bind, std::to_string(unreached.size()) + " vertices are reached by no bone (first: " + list +
                            "); they lie in parts of the mesh that no weighted joint's bone touches");
}

std::vector<VertexWeights> weights_from_distances(const std::vector<double>& distances, int bones,
                                                  const WeightOptions& o, const std::vector<double>& tail) {
  check_weight_options(o, bones);
  const size_t vertices = distances.size() / size_t(bones);
  std::vector<VertexWeights> out(vertices);
  std::vector<int> order;
  std::vector<double> w;
  std::vector<size_t> unreached;
  if (!tail.empty() && tail.size() != vertices) fail(ErrorKind::Internal, "weights: tail has the wrong size");
  for (size_t v = 0; v < vertices; ++v) {
    out[v] = select_top(&distances[v * bones], bones, o, tail.empty() ? 0.0 : tail[v], order, w);
    if (out[v].count == 0) unreached.push_back(v);
  }
  if (!unreached.empty()) fail_unreached_vertices(unreached);
  return out;
}

std::vector<double> distances_from_fixed_point(const std::vector<uint32_t>& distances,
                                               const std::vector<double>& offsets, int bones) {
  std::vector<double> d(distances.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < distances.size(); ++i)
    if (distances[i] != kUnreached) d[i] = double(distances[i]) / kDistanceUnits + offsets[i / size_t(bones)];
  return d;
}

std::vector<VertexWeights> weights_from_fixed_point(const std::vector<uint32_t>& distances,
                                                    const std::vector<double>& offsets, int bones,
                                                    const WeightOptions& options, const std::vector<double>& tail) {
  return weights_from_distances(distances_from_fixed_point(distances, offsets, bones), bones, options, tail);
}

const char* weight_method_name(WeightMethod m) {
  switch (m) {
    case WeightMethod::Heat: return "heat";
    case WeightMethod::Eq2: return "eq2";
    default: return "auto";
  }
}

bool parse_weight_method(const std::string& name, WeightMethod& method) {
  for (WeightMethod m : {WeightMethod::Auto, WeightMethod::Heat, WeightMethod::Eq2})
    if (name == weight_method_name(m)) {
      method = m;
      return true;
    }
  return false;
}

WeightMethod resolve_weight_method(WeightMethod m, bool anatomy) {
  if (m != WeightMethod::Auto) return m;
  return anatomy ? WeightMethod::Eq2 : WeightMethod::Heat;
}

}  // namespace aiw
