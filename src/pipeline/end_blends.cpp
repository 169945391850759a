#include "pipeline/end_blends.hpp"

#include <algorithm>
#include <cmath>

namespace aiw {

namespace {

// Per bone: the bones among its ancestors, as (links up, bone); and whether any bone lies below it.
struct BoneChains {
  std::vector<std::vector<std::pair<int, int>>> ancestors;
  std::vector<bool> leaf;
};

BoneChains bone_chains(const Skin& skin, const std::vector<int>& bone_joints) {
  const size_t n = bone_joints.size();
  std::vector<int> bone_of(skin.joints.size(), -1);
  for (size_t b = 0; b < n; ++b) bone_of[size_t(bone_joints[b])] = int(b);
  BoneChains c{std::vector<std::vector<std::pair<int, int>>>(n), std::vector<bool>(n, true)};
  for (size_t b = 0; b < n; ++b) {
    int links = 0;
    for (int j = skin.joints[size_t(bone_joints[b])].parent; j >= 0 && links <= int(skin.joints.size());
         j = skin.joints[size_t(j)].parent) {
      ++links;
      if (bone_of[size_t(j)] < 0) continue;
      c.ancestors[b].push_back({links, bone_of[size_t(j)]});
      c.leaf[size_t(bone_of[size_t(j)])] = false;
    }
  }
  return c;
}

// Whether influence k of vw is an ancestor of the vertex's largest bone two or more links up with an influence
// between them on the chain, every such influence at least as large as k's.
bool tail_of_chain(const VertexWeights& vw, int k, const std::vector<std::pair<int, int>>& ancestors) {
  const auto far =
      std::find_if(ancestors.begin(), ancestors.end(), [&](const auto& a) { return a.second == vw.bone[size_t(k)]; });
  if (far == ancestors.end() || far->first < 2) return false;
  bool between = false;
  for (auto a = ancestors.begin(); a != far; ++a)
    for (int i = 0; i < vw.count; ++i)
      if (vw.bone[size_t(i)] == a->second) {
        if (vw.weight[size_t(i)] < vw.weight[size_t(k)]) return false;
        between = true;
      }
  return between;
}

// Drops vw's tails of the chain (as tail_of_chain says) and renormalises; whether it dropped any.
bool drop_tails(VertexWeights& vw, const std::vector<std::pair<int, int>>& ancestors) {
  VertexWeights out;
  double total = 0;
  for (int k = 0; k < vw.count; ++k)
    if (k == 0 || !tail_of_chain(vw, k, ancestors)) {
      out.bone[size_t(out.count)] = vw.bone[size_t(k)];
      out.weight[size_t(out.count++)] = vw.weight[size_t(k)];
      total += vw.weight[size_t(k)];
    }
  if (out.count == vw.count) return false;
  for (int k = 0; k < out.count; ++k) out.weight[size_t(k)] = float(out.weight[size_t(k)] / total);
  vw = out;
  return true;
}

// Raises vw's weights to `power` and renormalises, when all its bones lie on the chain of its largest one.
bool sharpen_on_chain(VertexWeights& vw, const std::vector<std::pair<int, int>>& ancestors, double power) {
  if (vw.count < 2) return false;
  for (int k = 1; k < vw.count; ++k)
    if (std::none_of(ancestors.begin(), ancestors.end(), [&](const auto& a) { return a.second == vw.bone[size_t(k)]; }))
      return false;
  double raised[kMaxInfluences], total = 0;
  for (int k = 0; k < vw.count; ++k) total += raised[k] = std::pow(double(vw.weight[size_t(k)]), power);
  for (int k = 0; k < vw.count; ++k) vw.weight[size_t(k)] = float(raised[k] / total);
  return true;
}

// Weights in float summing to 1: the largest takes what the others leave.
void close_sum(VertexWeights& vw) {
  float others = 0;
  for (int k = vw.count - 1; k >= 1; --k) others += vw.weight[size_t(k)];
  vw.weight[0] = 1.0f - others;
}

}  // namespace

std::vector<size_t> blend_two_at_chain_ends(std::vector<VertexWeights>& weights, const Skin& skeleton,
                                            const std::vector<int>& bone_joints, double power) {
  const BoneChains chains = bone_chains(skeleton, bone_joints);
  std::vector<bool> wide(bone_joints.size(), false), changed(weights.size(), false);
  for (size_t v = 0; v < weights.size(); ++v) {
    VertexWeights& vw = weights[v];
    if (vw.count < 3 || !chains.leaf[vw.bone[0]]) continue;
    if (drop_tails(vw, chains.ancestors[vw.bone[0]])) changed[v] = true, wide[vw.bone[0]] = true;
  }
  std::vector<size_t> n(bone_joints.size(), 0);
  for (size_t v = 0; v < weights.size(); ++v) {
    VertexWeights& vw = weights[v];
    if (wide[vw.bone[0]] && power != 1.0 && sharpen_on_chain(vw, chains.ancestors[vw.bone[0]], power))
      changed[v] = true;
    if (changed[v]) close_sum(vw), ++n[vw.bone[0]];
  }
  return n;
}

}  // namespace aiw
