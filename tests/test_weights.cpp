// Tests of Eq. 2 and the top-K selection.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "cpu/weights.hpp"

using namespace aiw;

TEST_CASE("weights: Eq. 2 gives (1 / ((1-a) d + a d^2))^2", "[weights]") {
  CHECK(eq2_weight(2.0, 0.7) == Approx(std::pow(1.0 / (0.3 * 2 + 0.7 * 4), 2)));
  CHECK(eq2_weight(10.0, 0.0) == Approx(1.0 / 100.0));
  CHECK(eq2_weight(10.0, 1.0) == Approx(1.0 / 10000.0));
  CHECK(eq2_weight(0.0, 0.7) == eq2_weight(kMinWeightDistance, 0.7));  // clamped, finite
  CHECK(std::isfinite(eq2_weight(0.0, 0.7)));
  CHECK(eq2_weight(std::numeric_limits<double>::infinity(), 0.7) == 0.0);
}

TEST_CASE("weights: the K largest are kept, pruned and summed to 1", "[weights]") {
  const double inf = std::numeric_limits<double>::infinity();
  // one vertex, five bones
  const std::vector<double> d = {3.0, 1.0, 2.0, 30.0, inf};
  WeightOptions o;
  o.alpha = 0.7;
  o.max_influences = 2;
  o.prune = 0.0;
  auto w = weights_from_distances(d, 5, o);
  REQUIRE(w.size() == 1);
  CHECK(w[0].count == 2);
  CHECK(w[0].bone[0] == 1);
  CHECK(w[0].bone[1] == 2);
  const double w1 = eq2_weight(1.0, 0.7), w2 = eq2_weight(2.0, 0.7);
  CHECK(w[0].weight[0] == Approx(w1 / (w1 + w2)));
  CHECK(w[0].weight[0] + w[0].weight[1] == Approx(1.0).margin(1e-7));

  o.max_influences = 4;
  w = weights_from_distances(d, 5, o);
  CHECK(w[0].count == 4);  // the unreached bone never gets weight
  o.prune = 0.05;
  w = weights_from_distances(d, 5, o);
  // shares: d=1 -> 90.4%, d=2 -> 7.8%, d=3 -> 1.7%, d=30 -> ~0: the last two fall under 5%
  CHECK(w[0].count == 2);
  float sum = 0;
  for (int i = 0; i < w[0].count; ++i) sum += w[0].weight[i];
  CHECK(std::abs(sum - 1.0f) <= 1e-6f);
}

TEST_CASE("weights: ties keep the lower bone index first", "[weights]") {
  WeightOptions o;
  o.max_influences = 1;
  const auto w = weights_from_distances({2.0, 2.0, 2.0}, 3, o);
  CHECK(w[0].bone[0] == 0);
  CHECK(w[0].weight[0] == 1.0f);
}

TEST_CASE("weights: a vertex no bone reaches is an error, never NaN", "[weights]") {
  const double inf = std::numeric_limits<double>::infinity();
  WeightOptions o;
  try {
    weights_from_distances({1.0, inf, inf, inf}, 2, o);
    FAIL("expected an error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::Bind);
    CHECK(std::string(e.what()).find("1 vertices") != std::string::npos);
  }
}

TEST_CASE("weights: bad options are refused", "[weights]") {
  WeightOptions o;
  o.max_influences = 9;
  CHECK_THROWS_AS(weights_from_distances({1.0}, 1, o), Error);
  o.max_influences = 4;
  o.alpha = 1.5;
  CHECK_THROWS_AS(weights_from_distances({1.0}, 1, o), Error);
}
