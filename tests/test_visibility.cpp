// Tests of the heat weights' visibility (cpu/segment_occlusion.hpp, pipeline/bone_visibility.hpp, the `visible`
// argument of cpu/heat_weights.hpp) and of the hand-over between chains (pipeline/chain_handover.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "cpu/heat_weights.hpp"
#include "cpu/segment_occlusion.hpp"
#include "cpu/traversal_graph.hpp"
#include "pipeline/bone_visibility.hpp"
#include "pipeline/chain_handover.hpp"
#include "test_characters.hpp"

using namespace aiw;

namespace {

TriMesh mesh_of(const std::vector<test::CharacterPart>& parts) {
  TriMesh m;
  for (const test::CharacterPart& p : parts) {
    TriMesh one;
    one.positions = p.positions;
    for (size_t i = 0; i + 2 < p.indices.size(); i += 3)
      one.triangles.push_back({p.indices[i], p.indices[i + 1], p.indices[i + 2]});
    m.append(one);
  }
  return m;
}

uint32_t vertex_at(const TriMesh& m, const glm::vec3& p) {
  for (uint32_t v = 0; v < m.positions.size(); ++v)
    if (glm::length(m.positions[v] - p) < 1e-5f) return v;
  FAIL("no vertex at the point");
  return 0;
}

// A "C" of unit cubes in the (z, y) plane, one cube thick in x: a back column z = 0 (y 0..5), an upper jaw
// y = 4 and a lower jaw y = 0 (z 1..4), the mouth between them (y 1..4, z 1..4).
bool c_shape(int, int y, int z) { return z == 0 || y == 4 || y == 0; }
const glm::ivec3 kCells(1, 5, 5);

// The traversal graph of the cells (2 x 2 x 2 voxels each, a margin of one voxel): traversable where `open`.
TraversalGraph cells_graph(bool (*open)(int, int, int)) {
  GridSpec g;
  g.dims = kCells * 2 + 2;
  g.origin = glm::dvec3(-0.5);
  g.width = 0.5;
  std::vector<VoxelClass> cls(size_t(g.count()), VoxelClass::Exterior);
  for (int z = 0; z < 2 * kCells.z; ++z)
    for (int y = 0; y < 2 * kCells.y; ++y)
      for (int x = 0; x < 2 * kCells.x; ++x)
        if (open(x / 2, y / 2, z / 2)) cls[size_t(g.index(x + 1, y + 1, z + 1))] = VoxelClass::Interior;
  MuscleClasses classes;
  return build_traversal_graph(g, cls, {}, classes);
}

}  // namespace

TEST_CASE("segment occlusion: a segment into the body crosses nothing, one through it crosses its far side",
          "[visibility]") {
  const auto cube = [](int, int, int) { return true; };
  const TriMesh box = mesh_of({test::cells_part({0, 0, 0}, 1.0f, {2, 2, 2}, cube, 0)});
  const SegmentOcclusion occ(box);
  const uint32_t v = vertex_at(box, {0, 1, 1});  // the middle of the -x face
  CHECK(occ.crossing(v, {1, 1, 1}, 0.0) == Crossing::None);
  CHECK(occ.crossing(v, {1.9, 1.2, 0.9}, 0.0) == Crossing::None);
  CHECK(occ.crossing(v, {3, 1, 1}, 0.0) == Crossing::OwnPart);
  CHECK(occ.crossing(v, {2.1, 1, 1}, 0.2) == Crossing::None);  // the crossing lies within the end slack
  CHECK(occ.crossing(v, {2.1, 1, 1}, 0.05) == Crossing::OwnPart);
  // a second box beyond the first: another part of the skin
  const TriMesh two = mesh_of(
      {test::cells_part({0, 0, 0}, 1.0f, {2, 2, 2}, cube, 0), test::cells_part({3, 0, 0}, 1.0f, {2, 2, 2}, cube, 0)});
  const SegmentOcclusion occ2(two);
  CHECK(occ2.crossing(vertex_at(two, {0, 1, 1}), {4, 1, 1}, 0.0) == Crossing::OtherPart);
  CHECK(occ2.crossing(vertex_at(two, {3, 1, 1}), {4, 1, 1}, 0.0) == Crossing::None);
}

TEST_CASE("segment occlusion: flat skins (one sheet, two parallel sheets)", "[visibility]") {
  const auto sheet = [](float z) {
    test::CharacterPart p;
    for (int j = 0; j <= 4; ++j)
      for (int i = 0; i <= 4; ++i) p.positions.push_back({float(i), float(j), z});
    for (uint32_t j = 0; j < 4; ++j)
      for (uint32_t i = 0; i < 4; ++i) {
        const uint32_t a = j * 5 + i;
        p.indices.insert(p.indices.end(), {a, a + 1, a + 6, a, a + 6, a + 5});
      }
    return p;
  };
  const TriMesh one = mesh_of({sheet(0)});
  const SegmentOcclusion occ(one);
  CHECK(occ.crossing(vertex_at(one, {0, 0, 0}), {3.5, 2.5, 1}, 0.0) == Crossing::None);  // leaves the sheet
  CHECK(occ.crossing(vertex_at(one, {0, 0, 0}), {3.5, 2.5, -1}, 0.0) == Crossing::None);
  const TriMesh two = mesh_of({sheet(0), sheet(1)});
  const SegmentOcclusion occ2(two);
  CHECK(occ2.crossing(vertex_at(two, {0, 0, 0}), {2.5, 2.5, 2}, 0.0) == Crossing::OtherPart);
  CHECK(occ2.crossing(vertex_at(two, {0, 0, 0}), {2.5, 2.5, 0.5}, 0.0) == Crossing::None);
}

TEST_CASE("bone visibility: a lower jaw does not see a bone across the open mouth, but a grazing segment does",
          "[visibility]") {
  const TriMesh head = mesh_of({test::cells_part({0, 0, 0}, 1.0f, kCells, c_shape, 0)});
  const SegmentOcclusion occ(head);
  const std::vector<std::vector<glm::dvec3>> points = {{{0.5, 4.5, 3.5}}, {{0.5, 0.5, 3.5}}};  // upper, lower jaw
  const uint32_t floor = vertex_at(head, {0, 1, 3});  // the top of the lower jaw (the mouth's floor)
  const uint32_t chin = vertex_at(head, {0, 0, 3});   // its underside
  const TraversalGraph graph = cells_graph(c_shape);  // the mouth is outside the body
  const NearestSources sources(head, points);
  const BoneVisible visible = bone_visibility(head, graph, sources, occ);
  CHECK_FALSE(visible(chin, 0));  // through the lower jaw, the mouth and the palate
  CHECK_FALSE(visible(floor, 0));
  CHECK(visible(chin, 1));  // its own jaw
  // the same surface, but every voxel of the box counted in the body: crossings of the skin's own part no longer
  // hide (they graze the surface rather than leave the body)
  const TraversalGraph solid = cells_graph([](int, int, int) { return true; });
  CHECK(bone_visibility(head, solid, sources, occ)(chin, 0));
}

TEST_CASE("heat weights: a vertex that cannot see its nearest bone takes its weights from its neighbours",
          "[visibility][heat]") {
  // a strip 0..10 along x: bone 0 at the left end, bone 1 at the right, bone 2 over the middle (x 4..6), nearest
  // there, and hidden from every vertex
  TriMesh m;
  const int nx = 40, ny = 2;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.positions.push_back({10.0f * float(i) / nx, float(j) / ny, 0.0f});
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = uint32_t(j * (nx + 1) + i), b = a + 1, c = a + uint32_t(nx + 2), d = a + uint32_t(nx + 1);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  std::vector<double> d;
  for (const glm::vec3& p : m.positions) {
    d.push_back(double(p.x) + 0.5);
    d.push_back(10.0 - double(p.x) + 0.5);
    d.push_back(std::max(0.0, std::abs(double(p.x) - 5.0) - 1.0) + 0.2);
  }
  const auto middle = [&](size_t v) { return std::abs(m.positions[v].x - 5.0f) < 0.9f; };
  const std::vector<VertexWeights> plain = heat_weights(m, d, {}, 3, 1.0, 4, 1);
  const BoneVisible hide_2 = [](size_t, uint32_t b) { return b != 2; };
  const std::vector<VertexWeights> seen = heat_weights(m, d, {}, 3, 1.0, 4, 2, hide_2);
  auto weight = [](const VertexWeights& w, int bone) {
    for (int i = 0; i < w.count; ++i)
      if (w.bone[size_t(i)] == bone) return double(w.weight[size_t(i)]);
    return 0.0;
  };
  for (size_t v = 0; v < m.positions.size(); ++v) {
    if (!middle(v)) continue;
    CHECK(weight(plain[v], 2) > 0.9);
    CHECK(weight(seen[v], 2) == 0.0);  // no heat from bone 2 anywhere: its solution is 0
    CHECK(weight(seen[v], 0) > 0.3);   // the two ends' heat meets here
    CHECK(weight(seen[v], 1) > 0.3);
  }
  // hidden from every vertex of the strip: the strip keeps its nearest bones (it would have no heat at all)
  const BoneVisible none = [](size_t, uint32_t) { return false; };
  const std::vector<VertexWeights> all_hidden = heat_weights(m, d, {}, 3, 1.0, 4, 1, none);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    REQUIRE(all_hidden[v].count == plain[v].count);
    for (int i = 0; i < plain[v].count; ++i) CHECK(all_hidden[v].weight[size_t(i)] == plain[v].weight[size_t(i)]);
  }
}

TEST_CASE(
    "chain hand-over: between bones of different chains the straight line decides, parent and child keep "
    "the voxel distance",
    "[visibility][heat]") {
  TriMesh m;  // one vertex (no triangle needed for the selection)
  m.positions = {{0, 0, 0}};
  HeatBones bones;
  bones.segments = {{{{-3, 0, 0}, {-2, 0, 0}}}, {{{1, 0, 0}, {2, 0, 0}}}};  // 2 and 1 away in a straight line
  bones.points = {{{-2, 0, 0}}, {{1, 0, 0}}};
  const std::vector<double> voxel = {1.5, 3.0};  // but bone 0 nearer along the voxels
  bones.links = {{0, 3}, {3, 0}};
  NearestSources sources(m, bones.points);
  const std::vector<double> apart = heat_selection(m, voxel, bones, sources, 1.0, 0.0, 0.75);
  REQUIRE(apart.size() == 2);
  CHECK(apart[0] == Approx(0.75 * 2 + 0.25 * 1.5));
  CHECK(apart[1] == Approx(0.75 * 1 + 0.25 * 3.0));
  CHECK(apart[1] < apart[0]);      // bone 1 chosen
  bones.links = {{0, 1}, {1, 0}};  // parent and child
  CHECK(heat_selection(m, voxel, bones, sources, 1.0, 0.0, 0.75) == voxel);
  CHECK(heat_selection(m, voxel, bones, sources, 1.0, 0.0, 0.0).empty());  // both rules off: the distances choose
  const std::vector<double> straight = straight_distances(m, voxel, bones, 0.5);  // in widths of 0.5
  CHECK(straight == std::vector<double>{4.0, 2.0});
}
