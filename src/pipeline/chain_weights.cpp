#include "pipeline/chain_weights.hpp"

#include <algorithm>
#include <cmath>

namespace aiw {

std::vector<std::vector<int>> hierarchy_links(const Skin& skin, const std::vector<int>& joints) {
  auto ancestors = [&](int j) {  // j, its parent, ..., the root
    std::vector<int> chain;
    for (; j >= 0 && chain.size() <= skin.joints.size(); j = skin.joints[size_t(j)].parent) chain.push_back(j);
    return chain;
  };
  const size_t n = joints.size();
  std::vector<std::vector<int>> chains(n);
  for (size_t i = 0; i < n; ++i) chains[i] = ancestors(joints[i]);
  std::vector<std::vector<int>> links(n);  // (not links(n, row): GCC 12's -Wfree-nonheap-object misfires on it)
  for (auto& row : links) row.assign(n, -1);
  for (size_t a = 0; a < n; ++a)
    for (size_t b = 0; b < n; ++b)
      for (size_t i = 0; i < chains[a].size() && links[a][b] < 0; ++i) {
        const auto it = std::find(chains[b].begin(), chains[b].end(), chains[a][i]);
        if (it != chains[b].end()) links[a][b] = int(i + size_t(it - chains[b].begin()));
      }
  return links;
}

static void sharpen_vertex(VertexWeights& vw, const std::vector<std::vector<int>>& links, double power, double prune) {
  // clusters of the vertex's influences: bones at most two links apart, transitively
  int cluster[kMaxInfluences];
  for (int k = 0; k < vw.count; ++k) cluster[k] = k;
  for (int a = 0; a < vw.count; ++a)
    for (int b = a + 1; b < vw.count; ++b) {
      const int l = links[vw.bone[size_t(a)]][vw.bone[size_t(b)]];
      if (l < 0 || l > 2 || cluster[a] == cluster[b]) continue;
      const int from = cluster[b], to = cluster[a];
      for (int k = 0; k < vw.count; ++k)
        if (cluster[k] == from) cluster[k] = to;
    }
  double share[kMaxInfluences] = {0};
  int clusters = 0;
  for (int k = 0; k < vw.count; ++k) clusters += share[cluster[k]] == 0, share[cluster[k]] += vw.weight[size_t(k)];
  if (clusters < 2) return;
  double norm = 0;
  for (int k = 0; k < vw.count; ++k)
    if (cluster[k] == k) norm += std::pow(share[k], power);
  std::vector<std::pair<double, int>> kept;  // (new weight, bone)
  for (int k = 0; k < vw.count; ++k) {
    const double s = share[cluster[k]];
    kept.push_back({vw.weight[size_t(k)] / s * std::pow(s, power) / norm, vw.bone[size_t(k)]});
  }
  std::sort(kept.begin(), kept.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  while (kept.size() > 1 && kept.back().first < prune) kept.pop_back();
  double total = 0;
  for (const auto& [w, b] : kept) total += w;
  VertexWeights out;
  out.count = int(kept.size());
  float others = 0;
  for (int k = out.count - 1; k >= 1; --k) {
    out.bone[size_t(k)] = uint16_t(kept[size_t(k)].second);
    out.weight[size_t(k)] = float(kept[size_t(k)].first / total);
    others += out.weight[size_t(k)];
  }
  out.bone[0] = uint16_t(kept[0].second);
  out.weight[0] = 1.0f - others;
  vw = out;
}

void sharpen_between_chains(std::vector<VertexWeights>& weights, const std::vector<std::vector<int>>& links,
                            double power, double prune) {
  if (power == 1.0) return;
  for (VertexWeights& vw : weights) sharpen_vertex(vw, links, power, prune);
}

}  // namespace aiw
