// The heat weights from the K nearest bones (pipeline/heat_candidates.hpp): on random bodies, the rows completed
// where a left-out bone could be chosen give the heat weights what every bone's field gives them: the same
// nearest bones (within the tie), the same distance of those, and a finite distance wherever a bone reaches.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "cpu/nearest_bones.hpp"
#include "cpu/weights.hpp"
#include "pipeline/chain_handover.hpp"
#include "pipeline/heat_candidates.hpp"
#include "pipeline/sampling.hpp"
#include "test_random_problem.hpp"

using namespace aiw;

namespace {

// A skin of `n` vertices in random voxels of the body, on random triangles (their normals point anywhere).
TriMesh random_skin(std::mt19937& rng, const test::RandomCase& c, size_t n, std::vector<int32_t>& sample,
                    std::vector<double>& offsets) {
  TriMesh m;
  std::uniform_real_distribution<double> jitter(-0.45, 0.45);
  for (size_t v = 0; v < n; ++v) {
    const uint32_t s = uint32_t(rng() % c.graph.size());
    const glm::dvec3 centre = c.grid.center(c.grid.coord(c.graph.voxel_of_compact[s]));
    const glm::dvec3 p = centre + c.grid.width * glm::dvec3(jitter(rng), jitter(rng), jitter(rng));
    m.positions.push_back(glm::vec3(p));
    sample.push_back(int32_t(s));
    offsets.push_back(glm::length(glm::dvec3(m.positions.back()) - centre) / c.grid.width);
  }
  for (size_t t = 0; t < n; ++t) m.triangles.push_back({uint32_t(rng() % n), uint32_t(rng() % n), uint32_t(rng() % n)});
  return m;
}

// Bones as the bind gives them: source voxel centres, a segment between two of them, random link distances.
HeatBones random_bones(std::mt19937& rng, const test::RandomCase& c, const DistanceProblem& p) {
  HeatBones hb;
  const size_t nb = p.bones();
  for (size_t b = 0; b < nb; ++b) {
    hb.points.emplace_back();
    for (uint32_t s : p.sources[b])
      hb.points.back().push_back(c.grid.center(c.grid.coord(c.graph.voxel_of_compact[s])));
    hb.segments.push_back({{hb.points.back().front(), hb.points.back().back()}});
  }
  hb.links.assign(nb, std::vector<int>(nb, 0));
  for (size_t a = 0; a < nb; ++a)
    for (size_t b = a + 1; b < nb; ++b) hb.links[a][b] = hb.links[b][a] = int(rng() % 4) - 1;
  return hb;
}

// Per vertex: the bones within the tie of the selection's least, and the least distance among them.
std::vector<std::pair<std::vector<size_t>, double>> chosen(const std::vector<double>& d,
                                                           const std::vector<double>& selection, size_t nb) {
  const std::vector<double>& s = selection.empty() ? d : selection;
  std::vector<std::pair<std::vector<size_t>, double>> out;
  for (size_t v = 0; v * nb < s.size(); ++v) {
    const double best = *std::min_element(s.begin() + long(v * nb), s.begin() + long((v + 1) * nb));
    out.emplace_back();
    out.back().second = HUGE_VAL;
    for (size_t b = 0; b < nb; ++b)
      if (s[v * nb + b] <= best * (1 + 1e-4))
        out.back().first.push_back(b), out.back().second = std::min(out.back().second, d[v * nb + b]);
  }
  return out;
}

}  // namespace

TEST_CASE("heat candidates: the K nearest, completed, choose the nearest bones every bone's field chooses",
          "[weights][nearest]") {
  std::mt19937 rng(11);
  size_t searched = 0, compared = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const test::RandomCase c = test::random_case(rng, 7 + trial % 4);
    if (c.graph.size() < 4) continue;
    const DistanceProblem p = test::random_problem(rng, c, trial % 2 ? 26 : 6, 6 + trial % 7, 1 + trial % 3 / 2);
    const size_t nb = p.bones();
    const int k = 2 + trial % 3;
    std::vector<int32_t> sample;
    std::vector<double> offsets;
    const TriMesh mesh = random_skin(rng, c, 40, sample, offsets);
    const size_t nv = mesh.positions.size();
    std::vector<std::vector<uint32_t>> field;
    for (size_t b = 0; b < nb; ++b) field.push_back(anatomic_distance_dijkstra(p, b));
    const NearestBones near = nearest_bones(p, k, 1);
    std::vector<uint32_t> every(nv * nb), rows(nv * nb, kUnreached), kth(nv);
    for (size_t v = 0; v < nv; ++v) {
      const size_t s = size_t(sample[v]);
      kth[v] = near.distance[s * size_t(k) + size_t(k) - 1];
      for (size_t b = 0; b < nb; ++b) every[v * nb + b] = field[b][s];
      for (int j = 0; j < k; ++j)
        if (near.bone[s * size_t(k) + size_t(j)] != kNoBone)
          rows[v * nb + near.bone[s * size_t(k) + size_t(j)]] = near.distance[s * size_t(k) + size_t(j)];
    }
    const HeatBones hb = random_bones(rng, c, p);
    HeatRowsInput in;
    in.problem = &p;
    in.kth = &kth;
    in.sample = &sample;
    uint32_t parts = 0;
    const std::vector<uint32_t> component = connected_components(c.graph, p.neighbors, parts);
    in.component = &component;
    in.offsets = &offsets;
    in.mesh = &mesh;
    in.bones = &hb;
    in.width = c.grid.width;
    in.facing = std::vector<double>{1, 0, 3}[size_t(trial) % 3];
    in.handover = std::vector<double>{0.75, 0, 0.4, 1}[size_t(trial) % 4];
    in.threads = 1 + trial % 2;
    NearestSources sources_k(mesh, hb.points), sources_all(mesh, hb.points);
    const HeatRows hr = complete_heat_rows(in, sources_k, rows);
    searched += hr.searched;
    const std::vector<double> d_k = heat_distances(in, rows);
    const std::vector<double> d_all = distances_from_fixed_point(every, offsets, int(nb));
    const auto got = chosen(d_k, heat_selection(mesh, d_k, hb, sources_k, in.width, in.facing, in.handover), nb);
    const auto want = chosen(d_all, heat_selection(mesh, d_all, hb, sources_all, in.width, in.facing, in.handover), nb);
    for (size_t v = 0; v < nv; ++v) {
      INFO("trial " << trial << " vertex " << v << " k " << k << " facing " << in.facing << " handover "
                    << in.handover);
      for (size_t b = 0; b < nb; ++b) REQUIRE(std::isfinite(d_k[v * nb + b]) == std::isfinite(d_all[v * nb + b]));
      if (!std::isfinite(want[v].second)) continue;  // no bone reaches the vertex's voxel
      REQUIRE(got[v].first == want[v].first);
      REQUIRE(got[v].second == want[v].second);
      ++compared;
    }
  }
  CHECK(compared > 500);
  CHECK(searched > 0);  // rows were completed by the search, not only decided by the bounds
}
