#include "pipeline/compare.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <random>

#include "core/error.hpp"
#include "cpu/lbs.hpp"
#include "rig/bind_pose.hpp"

namespace aiw {

nlohmann::json CompareResult::to_json() const {
  nlohmann::json joints = nlohmann::json::array();
  for (const JointError& e : by_reference_joint)
    joints.push_back({{"skin", e.skin},
                      {"joint", e.joint},
                      {"name", e.name},
                      {"vertices", e.vertices},
                      {"error_share", e.error_share},
                      {"rms", e.rms}});
  return {{"vertices", vertices},
          {"deformation_rms", deformation_rms},
          {"deformation_p99", deformation_p99},
          {"weight_difference", weight_difference},
          {"dominant_agreement", dominant_agreement},
          {"skipped_reference_vertices", skipped_reference_vertices},
          {"by_reference_joint", joints}};
}

// Skin matrices of one random pose: every joint's bind-local transform followed by a random rotation.
static std::vector<glm::dmat4> random_pose(const Skin& skin, const BindPose& bind, std::mt19937& rng,
                                           double max_angle) {
  const size_t n = skin.joints.size();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<glm::dmat4> posed(n), out(n);
  std::vector<bool> done(n, false);
  std::vector<glm::dmat4> rot(n);
  for (size_t j = 0; j < n; ++j) {
    glm::dvec3 axis;
    do axis = {u(rng), u(rng), u(rng)};
    while (glm::length(axis) < 1e-3 || glm::length(axis) > 1.0);
    const double angle = glm::radians(max_angle) * u(rng);
    rot[j] = glm::dmat4(glm::mat3_cast(glm::angleAxis(angle, glm::normalize(axis))));
  }
  // joints are not guaranteed to be listed parents first: resolve recursively
  std::function<const glm::dmat4&(size_t)> world = [&](size_t j) -> const glm::dmat4& {
    if (!done[j]) {
      const int p = skin.joints[j].parent;
      if (p < 0)
        posed[j] = bind.bind_world[j] * rot[j];
      else
        posed[j] = world(size_t(p)) * (glm::inverse(bind.bind_world[p]) * bind.bind_world[j]) * rot[j];
      done[j] = true;
    }
    return posed[j];
  };
  for (size_t j = 0; j < n; ++j) out[j] = world(j) * glm::inverse(bind.bind_world[j]);
  return out;
}

namespace {

// Throws Error(Input) unless the two files have the same skinned primitives, each with weights, and b's
// weights are usable wherever a's are.
void check_comparable(const GltfDocument& a, const GltfDocument& b) {
  if (a.primitives.size() != b.primitives.size())
    fail(ErrorKind::Input, a.path + " and " + b.path + " do not have the same skinned primitives (" +
                               std::to_string(a.primitives.size()) + " against " + std::to_string(b.primitives.size()) +
                               ")");
  for (size_t i = 0; i < a.primitives.size(); ++i) {
    const auto& pa = a.primitives[i];
    const auto& pb = b.primitives[i];
    if (pa.positions.size() != pb.positions.size() || pa.skin != pb.skin)
      fail(ErrorKind::Input, a.path + " and " + b.path + ": skinned primitive " + std::to_string(i) + " (mesh " +
                                 std::to_string(pa.mesh) + ") differs in vertex count or skin");
    if (pa.original_influences == 0 || pb.original_influences == 0)
      fail(ErrorKind::Input, (pa.original_influences == 0 ? a.path : b.path) + ": mesh " + std::to_string(pa.mesh) +
                                 " has no weights to compare");
    for (size_t v = 0; v < pb.positions.size(); ++v)
      if (pa.original_valid[v] && !pb.original_valid[v])
        fail(ErrorKind::Input, b.path + ": mesh " + std::to_string(pb.mesh) + " primitive " +
                                   std::to_string(pb.primitive) + " vertex " + std::to_string(v) +
                                   " has unusable weights (NaN, negative, all zero or a joint outside the skin) "
                                   "where the reference's are usable: there is nothing to score");
  }
}

// Per primitive and vertex: the joint of the reference's largest weight, or -1 where a's weights are unusable.
using Dominant = std::vector<std::vector<int>>;

// (skin, joint) -> (vertices whose reference's dominant joint it is, their squared error summed over the poses)
using ErrorByJoint = std::map<std::pair<int, int>, std::pair<size_t, double>>;

// The error share and RMS by the reference's dominant joint, largest share first.
void error_by_joint(const GltfDocument& a, const ErrorByJoint& by_joint, int poses, CompareResult& r) {
  double total = 0;
  for (const auto& [key, e] : by_joint) total += e.second;
  for (const auto& [key, e] : by_joint)
    r.by_reference_joint.push_back({key.first, key.second, a.skins[size_t(key.first)].joints[size_t(key.second)].name,
                                    e.first, total > 0 ? e.second / total : 0.0,
                                    std::sqrt(e.second / double(std::max<size_t>(1, e.first * size_t(poses))))});
  std::stable_sort(r.by_reference_joint.begin(), r.by_reference_joint.end(),
                   [](const JointError& x, const JointError& y) { return x.error_share > y.error_share; });
}

// Per vertex with usable reference weights, half the L1 distance of the two weight vectors (by joint), and
// whether the largest weights' joints agree; into r.vertices, r.skipped_reference_vertices,
// r.weight_difference and r.dominant_agreement. Returns the reference's dominant joints.
Dominant compare_vertex_weights(const GltfDocument& a, const GltfDocument& b, CompareResult& r) {
  double wdiff = 0;
  size_t agree = 0;
  Dominant dominant(a.primitives.size());
  for (size_t i = 0; i < a.primitives.size(); ++i) dominant[i].assign(a.primitives[i].positions.size(), -1);
  auto top = [](const std::map<int, double>& m) {
    int best = -1;
    double bw = -1;
    for (const auto& [j, w] : m)
      if (w > bw) bw = w, best = j;
    return best;
  };
  for (size_t i = 0; i < a.primitives.size(); ++i) {
    const auto& pa = a.primitives[i];
    const auto& pb = b.primitives[i];
    for (size_t v = 0; v < pa.positions.size(); ++v) {
      if (!pa.original_valid[v]) {
        ++r.skipped_reference_vertices;
        continue;
      }
      std::map<int, double> wa, wb;
      for (int k = 0; k < kMaxInfluences; ++k) {
        if (pa.original_weights[v][k] != 0) wa[pa.original_joints[v][k]] += pa.original_weights[v][k];
        if (pb.original_weights[v][k] != 0) wb[pb.original_joints[v][k]] += pb.original_weights[v][k];
      }
      double d = 0;
      for (const auto& [j, w] : wa) d += std::abs(w - (wb.count(j) ? wb[j] : 0.0));
      for (const auto& [j, w] : wb)
        if (!wa.count(j)) d += w;
      wdiff += 0.5 * d;
      agree += top(wa) == top(wb);
      dominant[i][v] = top(wa);
      ++r.vertices;
    }
  }
  if (r.vertices == 0)
    fail(ErrorKind::Input, a.path + ": no vertex has usable stored weights (all " +
                               std::to_string(r.skipped_reference_vertices) +
                               " are NaN, negative or zero): nothing to score");
  r.weight_difference = wdiff / double(std::max<size_t>(1, r.vertices));
  r.dominant_agreement = double(agree) / double(std::max<size_t>(1, r.vertices));
  return dominant;
}

// Per random pose, the RMS and 99th percentile of the distance between the two skinned meshes, in
// bounding-box diagonals, over the vertices with usable reference weights; averaged over the poses into
// r.deformation_rms and r.deformation_p99, and by the reference's dominant joint into r.by_reference_joint.
void compare_deformations(const GltfDocument& a, const GltfDocument& b, const CompareOptions& o, double diag,
                          const Dominant& dominant, CompareResult& r) {
  std::vector<std::string> warnings;
  std::vector<BindPose> bind;
  for (const auto& s : a.skins) bind.push_back(joint_bind_positions(s, diag, warnings));
  std::mt19937 rng(o.seed);
  double rms_sum = 0, p99_sum = 0;
  ErrorByJoint by_joint;
  for (size_t i = 0; i < a.primitives.size(); ++i)
    for (int j : dominant[i])
      if (j >= 0) ++by_joint[{a.primitives[i].skin, j}].first;
  for (int pose = 0; pose < o.poses; ++pose) {
    std::vector<std::vector<glm::dmat4>> mats;
    for (size_t s = 0; s < a.skins.size(); ++s)
      mats.push_back(random_pose(a.skins[s], bind[s], rng, o.max_angle_degrees));
    std::vector<double> dists;
    double sq = 0;
    for (size_t i = 0; i < a.primitives.size(); ++i) {
      const auto& pa = a.primitives[i];
      const auto& pb = b.primitives[i];
      const auto va = skin_positions(pa.positions, pa.original_joints, pa.original_weights, mats[pa.skin]);
      const auto vb = skin_positions(pb.positions, pb.original_joints, pb.original_weights, mats[pa.skin]);
      for (size_t v = 0; v < va.size(); ++v) {
        if (!pa.original_valid[v]) continue;
        const double d = glm::length(glm::dvec3(va[v]) - glm::dvec3(vb[v])) / diag;
        dists.push_back(d);
        sq += d * d;
        by_joint[{pa.skin, dominant[i][v]}].second += d * d;
      }
    }
    rms_sum += std::sqrt(sq / double(std::max<size_t>(1, dists.size())));
    if (!dists.empty()) {
      const size_t k = std::min(dists.size() - 1, size_t(std::ceil(0.99 * double(dists.size()))) - 1);
      std::nth_element(dists.begin(), dists.begin() + long(k), dists.end());
      p99_sum += dists[k];
    }
  }
  r.deformation_rms = rms_sum / std::max(1, o.poses);
  r.deformation_p99 = p99_sum / std::max(1, o.poses);
  error_by_joint(a, by_joint, o.poses, r);
}

}  // namespace

CompareResult compare_weights(const GltfDocument& a, const GltfDocument& b, const CompareOptions& o) {
  check_comparable(a, b);
  CompareResult r;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& p : a.primitives)
    for (const auto& v : p.positions) lo = glm::min(lo, glm::dvec3(v)), hi = glm::max(hi, glm::dvec3(v));
  const double diag = glm::length(hi - lo);
  if (!(diag > 0)) fail(ErrorKind::Input, a.path + ": the skinned mesh has zero extent");
  const Dominant dominant = compare_vertex_weights(a, b, r);
  compare_deformations(a, b, o, diag, dominant, r);
  return r;
}

}  // namespace aiw
