// The weight of the bones a K-nearest row leaves out (pipeline/candidate_tail.hpp): its upper bound is at least
// what every bone's field gives them (0 where the row holds every bone that reaches the voxel), and with the
// searched value the prune keeps the same influences as with every bone's field; and Eq. 2 reading it.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "cpu/nearest_bones.hpp"
#include "cpu/weights.hpp"
#include "pipeline/candidate_tail.hpp"
#include "test_random_problem.hpp"

using namespace aiw;

TEST_CASE("left-out weight: bounds the bones beyond the K nearest, and the prune keeps what every field keeps",
          "[weights][nearest]") {
  std::mt19937 rng(5);
  int bounded = 0;
  size_t searched = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const test::RandomCase c = test::random_case(rng, 7 + trial % 4);
    if (c.graph.size() < 2) continue;
    const DistanceProblem p = test::random_problem(rng, c, trial % 2 ? 26 : 6, 6 + trial % 7, 1 + trial % 2);
    const int k = 2 + trial % 3;
    std::vector<std::vector<uint32_t>> field;
    for (size_t b = 0; b < p.bones(); ++b) field.push_back(anatomic_distance_dijkstra(p, b));
    const NearestBones near = nearest_bones(p, k, 1);
    const size_t nv = c.graph.size(), nb = p.bones();
    std::vector<int32_t> sample(nv);
    std::vector<double> offsets(nv);
    std::vector<uint32_t> sampled(nv * nb, kUnreached), kth(nv);
    for (size_t v = 0; v < nv; ++v) {
      sample[v] = int32_t(v);
      offsets[v] = std::uniform_real_distribution<double>(0.0, 0.87)(rng);
      kth[v] = near.distance[v * size_t(k) + size_t(k) - 1];
      for (int s = 0; s < k; ++s)
        if (near.bone[v * size_t(k) + size_t(s)] != kNoBone)
          sampled[v * nb + near.bone[v * size_t(k) + size_t(s)]] = near.distance[v * size_t(k) + size_t(s)];
    }
    LeftOutInput in;
    in.problem = &p;
    in.sampled = &sampled;
    in.kth = &kth;
    in.sample = &sample;
    in.offsets = &offsets;
    in.weights.prune = std::vector<double>{0.05, 0.1, 0.3}[size_t(trial) % 3];
    in.weights.max_influences = k;  // a bind's K is at least --max-influences
    const std::vector<double> bound = left_out_bound(in);
    const LeftOut lo = left_out_weight(in);
    REQUIRE(bound.size() == nv);
    REQUIRE(lo.tail.size() == nv);
    std::vector<double> all(nv * nb), cut(nv * nb);
    for (size_t v = 0; v < nv; ++v) {
      double truth = 0;
      for (size_t b = 0; b < nb; ++b) {
        const double d = field[b][v] == kUnreached ? HUGE_VAL : double(field[b][v]) / kDistanceUnits + offsets[v];
        all[v * nb + b] = d;
        cut[v * nb + b] = sampled[v * nb + b] == kUnreached ? HUGE_VAL : d;
        if (sampled[v * nb + b] == kUnreached) truth += eq2_weight(d, in.weights.alpha);
      }
      INFO("trial " << trial << " voxel " << v << " k " << k);
      REQUIRE(bound[v] >= truth * (1 - 1e-12));
      if (kth[v] == kUnreached) REQUIRE(bound[v] == 0.0);
      bounded += truth > 0;
    }
    searched += lo.searched;
    // the prune then keeps what it keeps with every bone's field (on the voxels some bone reaches)
    std::vector<size_t> reached;
    std::vector<double> all_r, cut_r, tail_r;
    for (size_t v = 0; v < nv; ++v)
      if (near.bone[v * size_t(k)] != kNoBone) {
        reached.push_back(v);
        all_r.insert(all_r.end(), all.begin() + long(v * nb), all.begin() + long((v + 1) * nb));
        cut_r.insert(cut_r.end(), cut.begin() + long(v * nb), cut.begin() + long((v + 1) * nb));
        tail_r.push_back(lo.tail[v]);
      }
    if (reached.empty()) continue;
    const auto every = weights_from_distances(all_r, int(nb), in.weights);
    const auto rows = weights_from_distances(cut_r, int(nb), in.weights, tail_r);
    for (size_t r = 0; r < reached.size(); ++r) {
      const size_t v = r;
      INFO("trial " << trial << " voxel " << reached[r] << " k " << k);
      REQUIRE(rows[v].count == every[v].count);
      for (int i = 0; i < every[v].count; ++i) REQUIRE(rows[v].bone[i] == every[v].bone[i]);
    }
  }
  CHECK(bounded > 100);  // the bound was tested where bones were left out
  CHECK(searched > 0);   // and the search where the bound left the prune undecided
}

TEST_CASE("weights: the left-out weight enters the prune's total, not the kept weights", "[weights]") {
  WeightOptions o;
  o.max_influences = 4;
  o.prune = 0.1;
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> d = {1.0, 1.1, 1.5, inf};  // bone 2's share: 12 % of the row
  const auto alone = weights_from_distances(d, 4, o);
  REQUIRE(alone[0].count == 3);
  // a tail as heavy as bone 0: bone 2's share of the total falls to 8 %, under the prune
  const auto with_tail = weights_from_distances(d, 4, o, {eq2_weight(1.0, o.alpha)});
  REQUIRE(with_tail[0].count == 2);
  CHECK(with_tail[0].weight[0] + with_tail[0].weight[1] == Approx(1.0));
  CHECK(with_tail[0].weight[0] / with_tail[0].weight[1] == Approx(eq2_weight(1.0, o.alpha) / eq2_weight(1.1, o.alpha)));
  // a zero tail changes nothing, bit for bit
  const auto zero = weights_from_distances(d, 4, o, {0.0});
  REQUIRE(zero[0].count == alone[0].count);
  for (int i = 0; i < alone[0].count; ++i) CHECK(zero[0].weight[i] == alone[0].weight[i]);
}
