// Where vertices read their distances (pipeline/sampling.hpp): connected components of the traversal
// graph against a plain flood fill on random grids, and vertices in unreached islands moving to the
// nearest voxel of a component that a bone reaches.
#include <catch2/catch.hpp>

#include <random>
#include <set>

#include "cpu/anatomic_distance.hpp"
#include "pipeline/sampling.hpp"
#include "test_meshes.hpp"

using namespace aiw;

namespace {

using test::on_border;
using test::unit_grid;

// The specification: a flood fill from each unlabelled voxel in index order.
std::vector<uint32_t> flood_fill_components(const TraversalGraph& g, int neighbors, uint32_t& count) {
  std::vector<uint32_t> label(g.size(), UINT32_MAX), stack;
  count = 0;
  for (uint32_t s = 0; s < g.size(); ++s) {
    if (label[s] != UINT32_MAX) continue;
    label[s] = count;
    stack.push_back(s);
    while (!stack.empty()) {
      const uint32_t u = stack.back();
      stack.pop_back();
      const glm::ivec3 c = g.spec.coord(g.voxel_of_compact[u]);
      for (const auto& o : neighbor_offsets(neighbors)) {
        const glm::ivec3 n = c + o.offset;
        if (!g.spec.contains(n)) continue;
        const int32_t v = g.compact_at(n);
        if (v >= 0 && label[v] == UINT32_MAX) label[v] = count, stack.push_back(uint32_t(v));
      }
    }
    ++count;
  }
  return label;
}

TraversalGraph graph_of(const GridSpec& g, const std::vector<VoxelClass>& cls) {
  MuscleClasses classes;
  return build_traversal_graph(g, cls, {}, classes);
}

}  // namespace

TEST_CASE("sampling: connected components equal a flood fill, labels in order of first voxel", "[sampling]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const GridSpec g = unit_grid({4 + int(rng() % 12), 4 + int(rng() % 12), 4 + int(rng() % 12)});
    const unsigned density = 2 + trial % 5;  // sparse grids have many islands, dense ones few
    std::vector<VoxelClass> cls(size_t(g.count()), VoxelClass::Exterior);
    for (int64_t i = 0; i < g.count(); ++i) {
      if (!on_border(g, g.coord(i)) && rng() % 8 < density) cls[size_t(i)] = VoxelClass::Interior;
    }
    const TraversalGraph graph = graph_of(g, cls);
    for (int neighbors : {6, 26}) {
      uint32_t count = 0, expected_count = 0;
      const auto labels = connected_components(graph, neighbors, count);
      const auto expected = flood_fill_components(graph, neighbors, expected_count);
      INFO("trial " << trial << ", " << neighbors << " neighbours");
      REQUIRE(count == expected_count);
      REQUIRE(labels == expected);
    }
  }
}

TEST_CASE("sampling: diagonal contact joins components under 26 neighbours only", "[sampling]") {
  const GridSpec g = unit_grid({6, 6, 6});
  std::vector<VoxelClass> cls(size_t(g.count()), VoxelClass::Exterior);
  cls[size_t(g.index(1, 1, 1))] = VoxelClass::Interior;
  cls[size_t(g.index(2, 2, 2))] = VoxelClass::Boundary;  // corner contact
  cls[size_t(g.index(4, 4, 1))] = VoxelClass::Interior;  // apart
  const TraversalGraph graph = graph_of(g, cls);
  uint32_t c6 = 0, c26 = 0;
  const std::vector<uint32_t> l6 = connected_components(graph, 6, c6), l26 = connected_components(graph, 26, c26);
  auto at = [&](const std::vector<uint32_t>& label, int x, int y, int z) {
    return label[size_t(graph.compact_of(g.index(x, y, z)))];
  };
  CHECK(c6 == 3);
  CHECK(std::set<uint32_t>(l6.begin(), l6.end()).size() == 3);
  CHECK(c26 == 2);
  CHECK(at(l26, 1, 1, 1) == at(l26, 2, 2, 2));
  CHECK(at(l26, 4, 4, 1) != at(l26, 1, 1, 1));
}

TEST_CASE("sampling: a vertex on an unreached island reads the nearest reached voxel", "[sampling]") {
  const GridSpec g = unit_grid({12, 5, 5});
  std::vector<VoxelClass> cls(size_t(g.count()), VoxelClass::Exterior);
  for (int x = 1; x <= 4; ++x) cls[size_t(g.index(x, 2, 2))] = VoxelClass::Interior;   // reached bar
  for (int x = 8; x <= 10; ++x) cls[size_t(g.index(x, 2, 2))] = VoxelClass::Interior;  // island
  const TraversalGraph graph = graph_of(g, cls);
  uint32_t count = 0;
  const auto comp = connected_components(graph, 26, count);
  REQUIRE(count == 2);
  const std::vector<bool> sourced = {true, false};
  size_t moved = 0;
  const std::vector<glm::vec3> vertices = {{2.5f, 2.5f, 2.5f}, {9.5f, 2.5f, 2.5f}, {6.2f, 2.5f, 2.5f}};
  const auto s = sample_voxels(graph, vertices, comp, sourced, moved);
  CHECK(moved == 2);
  CHECK(graph.voxel_of_compact[size_t(s[0])] == g.index(2, 2, 2));  // its own voxel
  CHECK(graph.voxel_of_compact[size_t(s[1])] == g.index(4, 2, 2));  // the bar's nearest end
  CHECK(graph.voxel_of_compact[size_t(s[2])] == g.index(4, 2, 2));  // outside the skin: nearest reached
}
