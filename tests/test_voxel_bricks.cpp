// Tests of the sparse voxel storage (core/voxel_bricks.hpp, cpu/traversal_graph.hpp), of the slab-by-slab
// voxelizer voxelize_skin_bricks against the whole-grid voxelize_skin, and of the splitting of long
// triangles in snap_triangles.
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <random>
#include <set>

#include "core/error.hpp"
#include "core/voxel_bricks.hpp"
#include "cpu/anatomic_distance.hpp"
#include "cpu/voxelize.hpp"
#include "test_meshes.hpp"

using namespace aiw;

namespace {

using test::box_mesh;
using test::grid_for;
using test::on_border;
using test::torus;
using test::unit_grid;
using test::uv_sphere;

std::vector<VoxelClass> random_classes(std::mt19937& rng, const GridSpec& g, int empty_in_4) {
  std::vector<VoxelClass> cls(size_t(g.count()), VoxelClass::Exterior);
  for (int64_t i = 0; i < g.count(); ++i)
    if (!on_border(g, g.coord(i)) && int(rng() % 4) >= empty_in_4)
      cls[size_t(i)] = rng() % 2 ? VoxelClass::Interior : VoxelClass::Boundary;
  return cls;
}

// Triangles with lattice vertices in [lo, hi) per axis (some segments, points and duplicates), as
// positions p/64 on a unit grid.
TriMesh random_soup(std::mt19937& rng, int triangles, int64_t lo, int64_t hi) {
  TriMesh m;
  std::uniform_int_distribution<int64_t> coord(lo, hi - 1);
  auto point = [&] { return glm::vec3(glm::dvec3(coord(rng), coord(rng), coord(rng)) / double(kLatticeUnits)); };
  for (int t = 0; t < triangles; ++t) {
    const unsigned base = unsigned(m.positions.size());
    glm::vec3 a = point(), b = point(), c = point();
    if (rng() % 8 == 0) b = a;
    m.positions.insert(m.positions.end(), {a, b, c});
    m.triangles.push_back({base, base + 1, base + 2});
    if (rng() % 6 == 0) m.triangles.push_back({base, base + 2, base + 1});
  }
  return m;
}

size_t differing(const std::vector<VoxelClass>& a, const std::vector<VoxelClass>& b) {
  REQUIRE(a.size() == b.size());
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

int64_t extent(const LatticeTriangle& t, int axis) {
  return std::max({t.v[0][axis], t.v[1][axis], t.v[2][axis]}) - std::min({t.v[0][axis], t.v[1][axis], t.v[2][axis]});
}

}  // namespace

TEST_CASE("voxel bricks: dense classes survive the round trip and every voxel reads back", "[voxelize][bricks]") {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 12; ++trial) {
    const GridSpec g = unit_grid(glm::ivec3(3 + int(rng() % 15), 3 + int(rng() % 15), 3 + int(rng() % 15)));
    const std::vector<VoxelClass> cls = random_classes(rng, g, trial % 4);
    const VoxelBricks b = VoxelBricks::from_dense(g, cls);
    CHECK(b.dense() == cls);
    std::array<uint64_t, 3> n = {0, 0, 0};
    for (int64_t i = 0; i < g.count(); ++i) {
      ++n[size_t(cls[size_t(i)])];
      REQUIRE(b.at(g.coord(i)) == cls[size_t(i)]);
    }
    CHECK(b.counts() == n);
    CHECK(b.at(glm::ivec3(-1, 0, 0)) == VoxelClass::Exterior);
    CHECK(b.at(g.dims) == VoxelClass::Exterior);
  }
}

TEST_CASE("traversal graph: compact lookups, neighbours and muscle classes follow the dense grid",
          "[distance][bricks]") {
  std::mt19937 rng(43);
  for (int trial = 0; trial < 12; ++trial) {
    const GridSpec g = unit_grid(glm::ivec3(3 + int(rng() % 15), 3 + int(rng() % 15), 3 + int(rng() % 15)));
    const std::vector<VoxelClass> cls = random_classes(rng, g, trial % 4);
    std::vector<uint64_t> masks(size_t(g.count()), 0);
    for (auto& m : masks) m = rng() % 3 == 0 ? rng() % 8 : 0;
    MuscleClasses classes;
    const TraversalGraph graph = build_traversal_graph(g, cls, masks, classes);
    size_t traversable = 0;
    std::vector<bool> seen(graph.size(), false);
    for (int64_t i = 0; i < g.count(); ++i) {
      const glm::ivec3 c = g.coord(i);
      const int32_t v = graph.compact_at(c);
      REQUIRE(v == graph.compact_of(i));
      if (cls[size_t(i)] == VoxelClass::Exterior) {
        REQUIRE(v == -1);
        continue;
      }
      ++traversable;
      REQUIRE(v >= 0);
      REQUIRE(size_t(v) < graph.size());
      REQUIRE(!seen[size_t(v)]);
      seen[size_t(v)] = true;
      REQUIRE(graph.voxel_of_compact[size_t(v)] == i);
      REQUIRE(graph.coord_of(uint32_t(v)) == c);
      REQUIRE(classes.masks[graph.muscle_class[size_t(v)]] == masks[size_t(i)]);
      for (int count : {6, 26}) {
        int32_t all[26];
        graph.neighbors(uint32_t(v), count, all);
        const auto& offs = neighbor_offsets(count);
        for (size_t k = 0; k < offs.size(); ++k) {
          const glm::ivec3 n = c + offs[k].offset;
          const int32_t expected =
              cls[size_t(g.index(n.x, n.y, n.z))] == VoxelClass::Exterior ? -1 : graph.compact_at(n);
          REQUIRE(graph.neighbor(uint32_t(v), offs[k].offset) == expected);
          REQUIRE(all[k] == expected);
        }
      }
    }
    CHECK(graph.size() == traversable);
    CHECK(graph.compact_at(glm::ivec3(0, -1, 0)) == -1);
    CHECK(classes.masks[0] == 0);
    CHECK(std::set<uint64_t>(classes.masks.begin(), classes.masks.end()).size() == classes.masks.size());
  }
}

TEST_CASE("traversal graph: a traversable voxel on the grid border is refused", "[distance][bricks]") {
  const GridSpec g = unit_grid(6);
  std::vector<VoxelClass> cls(size_t(g.count()), VoxelClass::Exterior);
  cls[size_t(g.index(5, 2, 2))] = VoxelClass::Interior;
  MuscleClasses classes;
  CHECK_THROWS_AS(build_traversal_graph(g, cls, {}, classes), Error);
}

TEST_CASE("snap: long triangles are split into short ones without opening a closed mesh", "[voxelize]") {
  // A closed tetrahedron 6000 voxels across, far beyond kMaxTriangleExtent (64 voxels).
  const GridSpec g = unit_grid(glm::ivec3(7000));
  TriMesh tet;
  tet.positions = {{1.3f, 2.7f, 3.1f}, {6001.7f, 10.2f, 4.9f}, {7.4f, 5003.3f, 9.8f}, {4.6f, 6.1f, 4200.5f}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::vector<LatticeTriangle> tris = snap_triangles(g, tet);
  CHECK(tris.size() > 1000);
  std::map<std::array<int64_t, 6>, int> directed;  // edge (a, b) -> count
  double volume = 0;
  for (const LatticeTriangle& t : tris) {
    for (int a = 0; a < 3; ++a) REQUIRE(extent(t, a) <= kMaxTriangleExtent);
    for (int i = 0; i < 3; ++i) {
      const glm::i64vec3 p = t.v[i], q = t.v[(i + 1) % 3];
      ++directed[{p.x, p.y, p.z, q.x, q.y, q.z}];
    }
    volume += glm::dot(glm::dvec3(t.v[0]), glm::cross(glm::dvec3(t.v[1]), glm::dvec3(t.v[2]))) / 6.0;
  }
  // closed and consistently oriented: every directed edge once, with its reverse once
  for (const auto& [e, n] : directed) {
    INFO("edge (" << e[0] << ", " << e[1] << ", " << e[2] << ") -> (" << e[3] << ", " << e[4] << ", " << e[5] << ")");
    REQUIRE(n == 1);
    REQUIRE(directed.count({e[3], e[4], e[5], e[0], e[1], e[2]}) == 1);
  }
  // the split moves points by at most half a lattice unit: the volume barely changes
  double exact = 0;
  for (const auto& t : tet.triangles) {
    const glm::dvec3 a(g.snap(glm::dvec3(tet.positions[t.x]))), b(g.snap(glm::dvec3(tet.positions[t.y]))),
        c(g.snap(glm::dvec3(tet.positions[t.z])));
    exact += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  CHECK(std::abs(volume - exact) < 1e-4 * std::abs(exact));
  // a short triangle stays as it is
  TriMesh small;
  small.positions = {{1, 1, 1}, {60, 2, 3}, {5, 50, 7}};
  small.triangles = {{0, 1, 2}};
  CHECK(snap_triangles(g, small).size() == 1);
}

TEST_CASE("voxelize: bricks built slab by slab equal the whole-grid classes", "[voxelize][bricks]") {
  std::mt19937 rng(20261217);
  SECTION("random soups, some far larger than the grid") {
    for (int round = 0; round < 12; ++round) {
      const glm::ivec3 n(4 + int(rng() % 20), 4 + int(rng() % 20), 4 + int(rng() % 30));
      const GridSpec g = unit_grid(n);
      const int64_t span = int64_t(std::max({n.x, n.y, n.z})) * kLatticeUnits;
      const bool large = round % 3 == 2;
      const TriMesh soup = random_soup(rng, 10 + int(rng() % 60), large ? -2 * span : -kLatticeUnits,
                                       large ? 3 * span : span + kLatticeUnits);
      const std::vector<VoxelClass> whole = voxelize_skin(g, soup);
      for (uint64_t slab : {uint64_t(1), uint64_t(n.x * n.y * 8), kCpuSlabVoxels}) {
        INFO("round " << round << ", grid " << n.x << "x" << n.y << "x" << n.z << ", slab voxels " << slab);
        REQUIRE(differing(voxelize_skin_bricks(g, soup, {}, slab).dense(), whole) == 0);
      }
    }
  }
  SECTION("closed solids") {
    for (const TriMesh& m :
         {uv_sphere(1.0, 40, 20), torus(1.0, 0.35, 48, 24), box_mesh(glm::dvec3(-1), glm::dvec3(1))}) {
      const GridSpec g = grid_for(m, 45);
      const std::vector<VoxelClass> whole = voxelize_skin(g, m);
      const VoxelBricks b = voxelize_skin_bricks(g, m, {}, uint64_t(g.dims.x) * g.dims.y * 4);
      REQUIRE(differing(b.dense(), whole) == 0);
      CHECK(b.counts()[size_t(VoxelClass::Interior)] > 0);
      CHECK(b.bricks() < size_t(g.count() / kVoxelBrickVoxels));
    }
  }
}
